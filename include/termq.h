/*
 * termq.h - asking the terminal what it can do (no curses): the primary
 * device attributes query DA1 (ESC [ c), whose reply lists attribute 4
 * when the terminal draws sixel graphics.  For the dashboard's in-terminal
 * plots (--plots sixel|text|png|window, auto by default).
 */
#ifndef ABSIM_TERMQ_H
#define ABSIM_TERMQ_H

/* Write ESC [ c to out_fd and read the reply from in_fd (a terminal: put
 * in non-canonical, no-echo mode for the query and restored after) for at
 * most timeout_ms milliseconds.  1: sixel (attribute 4), 0: a reply
 * without it, -1: no reply in time, not a terminal, or an error.  Bytes
 * read that are not part of the reply (keys typed meanwhile) are lost. */
int termq_sixel(int in_fd, int out_fd, int timeout_ms);

#endif
