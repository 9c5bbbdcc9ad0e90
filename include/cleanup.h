/*
 * cleanup.h - the signal and temporary-file rules of the headless commands
 * (run, show, presets, plot, and every command added later).
 *
 * Every temporary output file absim creates is registered here from the
 * moment it exists until it is renamed into place or removed.  On SIGINT,
 * SIGTERM, SIGHUP, SIGQUIT, SIGALRM, SIGXFSZ and SIGPIPE the handler unlinks
 * every registered file (unlink(2) is async-signal-safe; the list is a fixed
 * array of fixed-size paths, written only with the signals blocked), then
 * restores the default action and re-raises the signal, so absim ends by it
 * (status 128+N in a shell).  Files that must survive a kill (a sweep's
 * journal) are simply never registered.  The dashboard installs its own
 * handlers (terminal first) and calls cleanup_remove_all() from them.
 *
 * Call order: cleanup_install() once at start of a headless command;
 * id = cleanup_add(tmp_path) right after creating a temporary file;
 * cleanup_forget(id) right after its rename or unlink.
 */
#ifndef ABSIM_CLEANUP_H
#define ABSIM_CLEANUP_H

#define CLEANUP_MAX 16          /* temporary files alive at once */

void cleanup_install(void);
/* Register path; returns an id >= 0, or -1 (errno ENAMETOOLONG / ENOSPC)
 * when it cannot be tracked, in which case the caller must not create it. */
int cleanup_add(const char *path);
void cleanup_forget(int id);      /* -1 is a no-op */
/* Unlink every registered file now (async-signal-safe). */
void cleanup_remove_all(void);
/* mkstemp(tmpl) and cleanup_add(tmpl) with the signals blocked in between,
 * so no signal can leave the file behind: the descriptor, or -1 with errno
 * (nothing created).  *id gets the registry id (-1 on failure). */
int cleanup_mkstemp(char *tmpl, int *id);

#endif
