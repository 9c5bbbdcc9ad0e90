/*
 * termq.c - the DA1 query (termq.h); the reply is parsed by
 * plot_da1_has_sixel (plot.h).
 */
#include <errno.h>
#include <poll.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "plot.h"
#include "termq.h"
#include "monoclock.h"

static double mono_ms(void)
{
	return 1e3 * monoclock_s();
}

/* A complete reply CSI ? ... c is in buf. */
static int reply_complete(const char *buf, size_t n)
{
	return plot_da1_has_sixel(buf, n) >= 0;
}

int termq_sixel(int in_fd, int out_fd, int timeout_ms)
{
	struct termios old, raw;
	char buf[256];
	size_t n = 0;
	int rc = -1;

	if (!isatty(in_fd) || tcgetattr(in_fd, &old) != 0)
		return -1;
	raw = old;
	raw.c_lflag &= ~(tcflag_t)(ICANON | ECHO);
	raw.c_cc[VMIN] = 0;
	raw.c_cc[VTIME] = 0;
	if (tcsetattr(in_fd, TCSANOW, &raw) != 0)
		return -1;
	if (write(out_fd, "\033[c", 3) == 3) {
		double end = mono_ms() + timeout_ms;
		for (;;) {
			double left = end - mono_ms();
			struct pollfd pfd = { in_fd, POLLIN, 0 };
			int pr;
			ssize_t r;

			if (left <= 0)
				break;
			pr = poll(&pfd, 1, (int)left + 1);
			if (pr < 0 && errno == EINTR)
				continue;
			if (pr <= 0)
				break;
			r = read(in_fd, buf + n, sizeof buf - n);
			if (r < 0 && errno == EINTR)
				continue;
			if (r <= 0)
				break;
			n += (size_t)r;
			if (reply_complete(buf, n) || n == sizeof buf)
				break;
		}
		rc = plot_da1_has_sixel(buf, n);
	}
	tcsetattr(in_fd, TCSANOW, &old);
	return rc;
}
