/* core/progress.h — progress-and-cancel callback for long runs (STYLE M5, T4).
 * Called between steps (speed steps, time-step batches) with the fraction done in [0, 1]
 * of the current call. Return nonzero to cancel: the run stops at that step boundary and
 * returns CORE_E_CANCELLED. fn may be NULL. */
#ifndef CORE_PROGRESS_H
#define CORE_PROGRESS_H

typedef int (*core_progress_fn)(void *ctx, double fraction);

#endif
