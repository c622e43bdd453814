/* bench/bench.h — benchmarks of `make bench` beside bench/main.c's Campbell sweep (COORD rule
 * 2: one bench_<topic>() per file, called once from bench/main.c). Each prints figures and
 * ratios and returns 0, or nonzero when something could not be run (never on timing). */
#ifndef BENCH_BENCH_H
#define BENCH_BENCH_H

#include <stddef.h>

#include "core/campbell.h"

/* ---- shared by the benchmarks (bench/main.c) ---- */

/* Monotonic wall clock, seconds. */
double bench_now(void);
/* Whole file into a new NUL-terminated buffer (caller frees), its length into *len when len
 * is not NULL; NULL on failure. */
char *bench_read_file(const char *path, size_t *len);
#define BENCH_TRACK_MODES 8 /* the modes bench_campbell_sweep tracks */

/* One Campbell sweep of the bench's tracking (BENCH_TRACK_MODES, orders 1 and 2) on solver: create,
 * run [0, n) in n_threads contiguous ranges (two pthreads when n_threads > 1, as a Campbell job's
 * chunks run on the worker threads of one process), finish. *seconds = wall time of all
 * three; *out keeps the result (NULL on failure). */
core_code bench_campbell_sweep(const core_model *model,
                               const double *omegas,
                               size_t n,
                               core_eig_solver solver,
                               int n_threads,
                               core_campbell **out,
                               double *seconds,
                               core_err *err);
/* Number of (track, speed) entries whose wd, zeta or whirl differ bitwise between a and b
 * (NaN equal to NaN), plus one when the critical speed counts differ; SIZE_MAX when the track
 * or speed counts differ. */
size_t bench_campbell_differences(const core_campbell *a, const core_campbell *b);

/* bench/bench_bifurcation.c: bifurcation diagram of the reduced paper F model (300 speeds x
 * (400 + 200) revolutions) on two pthreads, and the export of one speed's equations for
 * bench/scipy_rub.py (file named by $BENCH_RUB_EXPORT; skipped when unset). */
int bench_bifurcation(void);

/* bench/bench_bearing.c: coefficients of the 12-pad T Fig 4 bearing at 100 speeds, and the
 * cost of the 45 MW Campbell diagram with computed bearings relative to typed ones, both
 * through api_job (issue 6). */
int bench_bearing(void);

/* bench/bench_sweep.c: a 101 x 101 stability map of the B/D generator (nonlinear pull, 5 %
 * stator eccentricity, static + stability per point) through api_job on one and two threads
 * (issue 4). */
int bench_sweep(void);

/* bench/bench_measure.c: bearing_load + spectrum of a 10-minute, 18-channel, 1 kHz synthetic
 * record through api_job: time and peak memory over the raw data size (issue 7). */
int bench_measure(void);
/* bench/bench_design.c: frf (1000 frequencies, and a 512-element refinement) and ucs (61
 * stiffnesses) of the 45 MW example (issue 17). */
int bench_design(void);

/* bench/bench_csv.c: transient and spectrum CSV exports of 12 500 .. 100 000 rows through
 * api_result_csv; the time ratio of each doubling (linear ~2) (issue 11). */
int bench_csv(void);

/* bench/bench_eig.c: Campbell sweeps of the 45 MW example refined to 8 ... 2048 elements,
 * banded against dense eigen-solver, ms per speed and growth (issue 12). */
int bench_eig(void);

/* bench/bench_mesh.c: ucs and calibrate of refined examples at 125, 500 and 2000 elements on
 * band storage, seconds and growth (issue 12). */
int bench_mesh(void);

/* bench/bench_queue.c: one tiny modal job's own compute (create + 1 chunk + finish), which
 * bench/bench_queue.py subtracts from a worker's time per queued job (issue 14). */
int bench_queue(void);

#endif
