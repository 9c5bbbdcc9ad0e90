/*
 * tui_lesson.h - lessons and watches of the dashboard (src/tui_lesson.c),
 * private to it; called by tui.c only.
 *
 * A watch pauses the run at an event: the break key (x: the next event of
 * the focused wheel, or of any wheel), and every step of a lesson.  While
 * a watch is armed the loop advances one output step a call
 * (tui_watch_tickwise) and asks tui_watch_hit after each, so the run
 * stops at the very tick of the event; a time trigger caps the target
 * time instead (tui_watch_time).
 *
 * A lesson (absim(1) LESSONS) is an INI file: a [lesson] section that
 * sets up the run or the comparison, then one section per step, in file
 * order, each with a trigger (a time, an event of the controller's phase
 * roles or of the wheels, or the stop), actions done when it fires
 * (pause, focus, a view, a plot, scrub to an event, the speed) and a
 * caption shown in a box until Space or n; N goes back a step (the screen
 * replays the instant that step fired).
 */
#ifndef ABSIM_TUI_LESSON_H
#define ABSIM_TUI_LESSON_H

#include "tui_app.h"

#define TUI_LESSON_MAX_SETS 16   /* set, set_a, set_b lines of a lesson, each */

/* Find and read the lesson NAME (./lessons/NAME.ini, the user's
 * lessons, the installed ones) or FILE into a new lesson; NULL with the
 * message (FILE:LINE: ...) in err. */
tui_lesson *tui_lesson_load(const char *name_or_file, char *err, size_t errlen);
void tui_lesson_free(tui_lesson *l);
/* The lesson's run set-up: the preset, compare (NULL) or compare_abs,
 * and its --set, --set-a, --set-b assignments (counts in n[3]). */
void tui_lesson_setup(const tui_lesson *l, const char **preset, const char **compare,
                      int *compare_abs, const char *const **sets, int n[3]);

/* Start the lesson of a (a->lesson): arm its first step. */
void tui_lesson_start(tui_app *a);
/* Space, n, N while a caption is shown: 1 when the lesson took the key. */
int tui_lesson_key(tui_app *a, int ch);
/* The caption box, over the panels. */
void tui_lesson_draw(tui_app *a);

/* x: arm (or disarm) the break at the next event. */
void tui_watch_break_key(tui_app *a);
/* A watch is armed on events: advance one output step a call. */
int tui_watch_tickwise(const tui_app *a);
/* The time an armed time trigger waits for (s), or INFINITY. */
double tui_watch_time(const tui_app *a);
/* After a run advanced (and once a pass): fire an armed watch whose
 * event happened, or whose time came; 1 when one fired (the run paused
 * when it asks so). */
int tui_watch_hit(tui_app *a);

#endif
