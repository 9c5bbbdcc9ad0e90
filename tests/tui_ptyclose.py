# absim tui on a pty that is not its controlling terminal, so closing the
# master sends no SIGHUP: read() then returns EIO, and absim must
# exit, not spin.
# Prints "exit STATUS after S s cpu C" or "hang".
import os, sys, time, signal
absim = sys.argv[1]
master, slave = os.openpty()
pid = os.fork()
if pid == 0:
    os.setsid()               # no controlling terminal at all
    os.close(master)
    for i in (0, 1, 2):
        os.dup2(slave, i)
    os.close(slave)
    os.environ['TERM'] = 'xterm'
    os.execv(absim, [absim, 'tui', 'default'])
os.close(slave)
time.sleep(1.5)
t0 = time.time()
os.close(master)
while True:
    r, st = os.waitpid(pid, os.WNOHANG)
    if r:
        break
    if time.time() - t0 > 5:
        os.kill(pid, signal.SIGKILL); os.waitpid(pid, 0)
        print("hang"); sys.exit(1)
    time.sleep(0.05)
ru = os.times()
code = os.WEXITSTATUS(st) if os.WIFEXITED(st) else 128 + os.WTERMSIG(st)
print("exit %d after %.2f s cpu %.2f" % (code, time.time() - t0, ru.children_user + ru.children_system))
