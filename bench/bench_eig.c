/* bench/bench_eig.c — the banded eigen-solver against the dense one (issue 12, "Benchmark"):
 * Campbell sweeps (101 speeds, 8 modes, orders 1 and 2) of examples/kaplan_45mw.json with its
 * shaft refined to 8, 32, 128, 512 and 2048 elements, through the core API on one thread, in
 * ms per speed (the fastest of 5 banded sweeps, of 3 at 2048 elements, be_sweeps; one dense
 * sweep) for the banded and (up to 512 elements) the dense
 * path, the banded sweep also on two threads as a Campbell job runs it on this 2-core machine
 * (its speeds in two chunks side by side, the result checked to be the same bits), the growth
 * t(2048) / t(128) of the banded one, and the largest relative frequency difference between
 * the two where both ran; the unbalance response (101 speeds) at 2048 elements; the reduction
 * (IRS onto the default masters, then the reduced M, C, G, K at one speed) and a reduced
 * transient (setup + 30 revolutions at rated speed) at 128, 512 and 2048 elements (dense
 * matrices at 128, band storage beyond core/reduce.h's CORE_REDUCE_DENSE_MAX_DOF), with their
 * growth from 512 to 2048; at 32, 128 and 512 elements the same sweep's eigen-solves by
 * ARPACK-NG (be_arpack: the measurement behind core/eig_banded.c's choice of its own Krylov
 * solver), CPU ms per speed, operator applications and the ratio to the banded sweep. Prints
 * figures and ratios only; nonzero only when a run fails. */
#include <arpack/arpack.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/report.h"
#include "api/unit.h"
#include "bench/bench.h"
#include "core/campbell.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/reduce.h"
#include "core/transient.h"
#include "core/unbalance.h"

#define BE_SPEEDS 101
#define BE_REPS   5 /* banded sweeps per figure, the fastest reported (be_sweeps); 3 at 2048 */
#define BE_PI     3.14159265358979323846

/* CPU time of this process: on the shared machine of make bench it leaves out the time other
 * processes take the core away (everything here runs on one thread). */
static double be_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The unit's model with its shaft split into `elements` elements in all (each section gets
 * a share proportional to its length, at least one). */
static core_model *be_model(const core_unit *base, size_t elements)
{
    core_unit u = *base;
    core_section *sec = malloc(u.n_sections * sizeof *sec);
    if (!sec)
        return NULL;
    double len = 0;
    for (size_t i = 0; i < u.n_sections; i++)
        len += u.sections[i].length;
    size_t left = elements;
    for (size_t i = 0; i < u.n_sections; i++) {
        sec[i] = u.sections[i];
        size_t e =
            i + 1 == u.n_sections ? left : (size_t)llround((double)elements * sec[i].length / len);
        if (e < 1)
            e = 1;
        if (e > left - (u.n_sections - 1 - i))
            e = left - (u.n_sections - 1 - i);
        sec[i].elements = e;
        left -= e;
    }
    u.sections = sec;
    core_model *m = NULL;
    core_err err;
    core_err_clear(&err);
    if (core_model_create(&u, &m, &err) != CORE_OK) {
        fprintf(stderr, "bench_eig: %zu elements: %s\n", elements, err.detail);
        m = NULL;
    }
    free(sec);
    return m;
}

/* The fastest of reps banded sweeps on one thread and of reps on two (bench_campbell_sweep),
 * run in turn: the machine of make bench is shared with other virtual machines, and phases of
 * a second or more at up to half speed (CPU time included) move single runs by 10 - 100 %; the
 * fastest run is the cost of the work itself. Seconds on one and on two threads and the
 * one-thread run's CPU seconds; *out1 and *out2 keep the last sweeps. 0, or -1 on failure. */
static int be_sweeps(const core_model *m,
                     const double *w,
                     int reps,
                     double t[2],
                     double *cpu,
                     core_campbell **out1,
                     core_campbell **out2)
{
    core_campbell **out[2] = {out1, out2};
    t[0] = t[1] = -1;
    *cpu = -1;
    for (int r = 0; r < reps; r++)
        for (int k = 0; k < 2; k++) {
            core_campbell_destroy(*out[k]);
            core_err err;
            core_err_clear(&err);
            double tk = 0, c0 = be_cpu();
            if (bench_campbell_sweep(m, w, BE_SPEEDS, CORE_EIG_BANDED, k + 1, out[k], &tk, &err) !=
                CORE_OK) {
                fprintf(stderr, "bench_eig: banded sweep: %s: %s\n", err.where, err.detail);
                return -1;
            }
            double c = be_cpu() - c0;
            if (t[k] < 0 || tk < t[k])
                t[k] = tk;
            if (k == 0 && (*cpu < 0 || c < *cpu))
                *cpu = c;
        }
    return 0;
}

/* Dense modal solves at the speeds w[idx[0..n)] : seconds per speed (-1 on failure), and the
 * largest relative difference of the 8 lowest frequencies to the banded sweep cb there. */
static double be_dense(const core_model *m,
                       const double *w,
                       const size_t *idx,
                       size_t n,
                       const core_campbell *cb,
                       double *diff)
{
    core_err err;
    core_err_clear(&err);
    core_eig_ws *ws = core_eig_ws_create_solver(m, CORE_EIG_DENSE, &err);
    core_modes *md =
        core_modes_create(core_model_n_dof(m), core_model_n_nodes(m), BENCH_TRACK_MODES, &err);
    double t = -1;
    *diff = 0;
    if (ws && md) {
        double sum = 0;
        size_t k;
        for (k = 0; k < n; k++) {
            double t0 = bench_now();
            if (core_eig_modes(m, w[idx[k]], ws, md, &err) != CORE_OK)
                break;
            sum += bench_now() - t0;
            const core_modes *mb = core_campbell_modes_at(cb, idx[k]);
            for (size_t j = 0; j < md->n_modes && j < mb->n_modes; j++) {
                double d = fabs(mb->modes[j].wd - md->modes[j].wd) / md->modes[j].wd;
                if (d > *diff)
                    *diff = d;
            }
        }
        if (k == n)
            t = sum / (double)n;
    }
    if (t < 0)
        fprintf(stderr, "bench_eig: dense solve: %s\n", err.detail);
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    return t;
}

/* Reduction (IRS, 1 pass, default masters) + its reduced matrices at w, then a reduced
 * transient of 30 revolutions at w: CPU seconds each into *t_red, *t_tr; 0, or -1 on failure. */
static int be_reduced(const core_model *m, double w, double *t_red, double *t_tr)
{
    size_t n = core_model_n_dof(m);
    unsigned char *mask = malloc(n);
    core_reduce *rd = NULL;
    core_transient *tr = NULL;
    double *mat = NULL;
    core_err err;
    core_err_clear(&err);
    int rc = -1;
    double t0 = be_cpu();
    if (!mask || core_reduce_masters_default(m, mask, &err) != CORE_OK ||
        core_reduce_create(n, mask, &rd, &err) != CORE_OK ||
        core_reduce_compute_auto(rd, m, w, CORE_REDUCE_IRS, 1, &err) != CORE_OK)
        goto out;
    size_t nm = core_reduce_n_master(rd);
    mat = malloc(4 * nm * nm * sizeof *mat);
    if (!mat || core_reduce_assemble(rd, m, w, NULL, mat, mat + nm * nm, mat + 2 * nm * nm,
                                     mat + 3 * nm * nm, &err) != CORE_OK)
        goto out;
    *t_red = be_cpu() - t0;
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = w;
    p.revolutions = 30;
    t0 = be_cpu();
    if (core_transient_create(m, rd, &p, &tr, &err) != CORE_OK ||
        core_transient_run(tr, NULL, NULL, &err) != CORE_OK)
        goto out;
    *t_tr = be_cpu() - t0;
    rc = 0;
out:
    if (rc != 0)
        fprintf(stderr, "bench_eig: reduced model: %s: %s\n", err.where, err.detail);
    core_transient_destroy(tr);
    core_reduce_destroy(rd);
    free(mat);
    free(mask);
    return rc;
}

/* ---- ARPACK-NG for comparison (issue 12: "ARPACK-NG unless you measure something better") -- */

/* y += A x for A in the band storage of core_model_assemble_band (half-bandwidth kd). */
static void be_band_mv(size_t n, size_t kd, const double *A, const double *x, double *y)
{
    size_t ld = 2 * kd + 1;
    for (size_t j = 0; j < n; j++) {
        size_t i0 = j > kd ? j - kd : 0, i1 = j + kd < n ? j + kd + 1 : n;
        for (size_t i = i0; i < i1; i++)
            y[i] += A[kd + i - j + j * ld] * x[j];
    }
}

/* The banded solver's operator for ARPACK's shift-invert mode 3 (bmat G, sigma = 0) on the
 * pencil A s = lambda B s of core/eig_banded.c, A = [[0, I], [-K, -D]], B = [[I, 0], [0, M]]:
 * s = A^-1 r is s1 = -K^-1 (r2 + D r1), s2 = r1, with K factored by dgbtrf and solved by
 * dgbtrs. Per speed: assembly, factor, dnaupd (nev 2 * 12 roots, the 12 modes the banded
 * sweep asks for 8 tracks; ncv 2 nev + 1 as scipy's eigs; tol 0 = machine precision) and
 * dneupd with the vectors. CPU seconds per speed into *t, OP applications per speed into
 * *nop, the largest relative difference of the 8 lowest wd to the banded sweep cb into *diff;
 * 0, or -1 on failure. One thread: ARPACK keeps state in Fortran SAVE variables (why core/
 * does not use it, core/eig_banded.c). */
static int be_arpack(const core_model *m,
                     const double *w,
                     const core_campbell *cb,
                     double *t,
                     double *nop,
                     double *diff)
{
    enum { NEV = 24, NCV = 2 * NEV + 1 };
    size_t n = core_model_n_dof(m), kd = core_model_band_kd(m), ld = 2 * kd + 1, ldab = 3 * kd + 1,
           N = 2 * n;
    int lworkl = 3 * NCV * NCV + 6 * NCV, rc = -1;
    double *band = malloc(5 * ld * n * sizeof *band), *ab = malloc(ldab * n * sizeof *ab);
    double *v = malloc(N * NCV * sizeof *v), *z = malloc(N * (NEV + 1) * sizeof *z);
    double *workd = malloc(3 * N * sizeof *workd), *workl = malloc((size_t)lworkl * sizeof *workl);
    double *resid = malloc(N * sizeof *resid);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    a_int *sel = calloc(NCV, sizeof *sel);
    double dr[NEV + 1], di[NEV + 1], workev[3 * NCV], wd[NEV + 1];
    long ops = 0;
    *diff = 0;
    double c0 = be_cpu();
    if (!band || !ab || !v || !z || !workd || !workl || !resid || !ipiv || !sel)
        goto out;
    double *M = band, *C = M + ld * n, *G = C + ld * n, *K = G + ld * n, *D = K + ld * n;
    for (size_t s = 0; s < BE_SPEEDS; s++) {
        core_err err;
        core_err_clear(&err);
        if (core_model_assemble_band(m, w[s], M, C, G, K, &err) != CORE_OK)
            goto out;
        for (size_t i = 0; i < ld * n; i++)
            D[i] = C[i] + w[s] * G[i];
        for (size_t j = 0; j < n; j++) {
            memset(ab + j * ldab, 0, kd * sizeof *ab);
            memcpy(ab + j * ldab + kd, K + j * ld, ld * sizeof *ab);
        }
        if (LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, (lapack_int)kd,
                                (lapack_int)kd, ab, (lapack_int)ldab, ipiv) != 0)
            goto out;
        a_int ido = 0, info = 0, iparam[11] = {0}, ipntr[14] = {0};
        iparam[0] = 1;    /* exact shifts */
        iparam[2] = 1000; /* restarts at most */
        iparam[6] = 3;    /* shift-invert */
        for (;;) {
            dnaupd_c(&ido, "G", (a_int)N, "LM", NEV, 0.0, resid, NCV, v, (a_int)N, iparam, ipntr,
                     workd, workl, lworkl, &info);
            double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
            if (ido == 2) { /* y = B x */
                memcpy(y, x, n * sizeof *y);
                memset(y + n, 0, n * sizeof *y);
                be_band_mv(n, kd, M, x + n, y + n);
            } else if (ido == -1 || ido == 1) {
                /* y = A^-1 r, r = B x (ido -1) or given (ido 1): y1 = -K^-1 (r2 + D r1), y2 = r1 */
                const double *r1 = ido == 1 ? workd + ipntr[2] - 1 : x;
                if (ido == 1) {
                    memcpy(y, r1 + n, n * sizeof *y);
                } else {
                    memset(y, 0, n * sizeof *y);
                    be_band_mv(n, kd, M, x + n, y);
                }
                be_band_mv(n, kd, D, r1, y);
                for (size_t i = 0; i < n; i++)
                    y[i] = -y[i];
                if (LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kd,
                                        (lapack_int)kd, 1, ab, (lapack_int)ldab, ipiv, y,
                                        (lapack_int)n) != 0)
                    goto out;
                memcpy(y + n, r1, n * sizeof *y);
                ops++;
            } else {
                break;
            }
        }
        if (info < 0 || iparam[4] < NEV) {
            fprintf(stderr, "bench_eig: dnaupd info %d, %d converged\n", (int)info, (int)iparam[4]);
            goto out;
        }
        dneupd_c(1, "A", sel, dr, di, z, (a_int)N, 0.0, 0.0, workev, "G", (a_int)N, "LM", NEV, 0.0,
                 resid, NCV, v, (a_int)N, iparam, ipntr, workd, workl, lworkl, &info);
        if (info != 0)
            goto out;
        size_t nw = 0;
        for (size_t j = 0; j < (size_t)iparam[4] && j < NEV + 1; j++)
            if (di[j] > 0 && -dr[j] / hypot(dr[j], di[j]) < 0.99)
                wd[nw++] = di[j];
        for (size_t a = 1; a < nw; a++) /* ascending */
            for (size_t b = a; b > 0 && wd[b - 1] > wd[b]; b--) {
                double q = wd[b];
                wd[b] = wd[b - 1];
                wd[b - 1] = q;
            }
        const core_modes *mb = core_campbell_modes_at(cb, s);
        for (size_t j = 0; j < BENCH_TRACK_MODES && j < mb->n_modes; j++) {
            double d = j < nw ? fabs(wd[j] - mb->modes[j].wd) / mb->modes[j].wd : 1;
            if (d > *diff)
                *diff = d;
        }
    }
    rc = 0;
out:
    *t = (be_cpu() - c0) / BE_SPEEDS;
    *nop = (double)ops / BE_SPEEDS;
    if (rc != 0)
        fprintf(stderr, "bench_eig: ARPACK comparison failed\n");
    free(band);
    free(ab);
    free(v);
    free(z);
    free(workd);
    free(workl);
    free(resid);
    free(ipiv);
    free(sel);
    return rc;
}

int bench_eig(void)
{
    static const size_t sizes[] = {8, 32, 128, 512, 2048};
    char *json = bench_read_file("examples/kaplan_45mw.json", NULL);
    api_unit *unit = NULL;
    api_report rep;
    api_report_init(&rep);
    if (!json || api_unit_parse(json, strlen(json), &unit, &rep) != CORE_OK) {
        fprintf(stderr, "bench_eig: cannot read examples/kaplan_45mw.json\n");
        free(json);
        return 1;
    }
    const core_unit *u = api_unit_core(unit);
    double w[BE_SPEEDS], top = 2.0 * (u->rated_speed > 0 ? u->rated_speed : 125 * BE_PI / 30);
    size_t all[BE_SPEEDS];
    static const size_t few[] = {50}; /* a dense solve at 512 elements takes ~30 s */
    for (size_t s = 0; s < BE_SPEEDS; s++) {
        w[s] = top * (double)s / (BE_SPEEDS - 1);
        all[s] = s;
    }
    int status = 0;
    double tb[5] = {0}, tc[5] = {0}, tred[5] = {0}, ttr[5] = {0}, tw2[5] = {0};
    for (size_t k = 0; k < 5; k++) {
        core_model *m = be_model(u, sizes[k]);
        if (!m) {
            status = 1;
            continue;
        }
        core_campbell *cbb = NULL, *cb2 = NULL;
        double t[2];
        if (be_sweeps(m, w, sizes[k] < 2048 ? BE_REPS : 3, t, &tc[k], &cbb, &cb2) != 0) {
            status = 1; /* be_sweeps said why; nothing of this mesh is reported */
            core_campbell_destroy(cb2);
            core_campbell_destroy(cbb);
            core_model_destroy(m);
            continue;
        }
        tb[k] = t[0] / BE_SPEEDS;
        tw2[k] = t[1] / BE_SPEEDS;
        tc[k] /= BE_SPEEDS;
        double td = 0, diff = 0;
        if (cbb && sizes[k] <= 512) {
            td = sizes[k] < 512 ? be_dense(m, w, all, BE_SPEEDS, cbb, &diff)
                                : be_dense(m, w, few, 1, cbb, &diff);
            if (td < 0)
                status = 1;
        }
        if (td > 0)
            printf("eig: %4zu elements (%5zu DOF): banded %8.3f ms/speed (CPU %7.3f, fastest of "
                   "%d), dense %9.3f ms/speed (%s speeds, one run), dense/banded %.1f, max rel. "
                   "wd difference %.1e\n",
                   sizes[k], core_model_n_dof(m), tb[k] * 1e3, tc[k] * 1e3, BE_REPS, td * 1e3,
                   sizes[k] < 512 ? "101" : "1", td / tb[k], diff);
        else
            printf("eig: %4zu elements (%5zu DOF): banded %8.3f ms/speed (CPU %7.3f, fastest of "
                   "%d), dense not run\n",
                   sizes[k], core_model_n_dof(m), tb[k] * 1e3, tc[k] * 1e3,
                   sizes[k] < 2048 ? BE_REPS : 3);
        if (cbb && cb2) {
            /* the same sweep as a Campbell job runs it on this machine: its speeds in two
             * chunks on two threads (server/worker.c), the result the same bits */
            if (bench_campbell_differences(cbb, cb2) != 0) {
                fprintf(stderr,
                        "bench_eig: %zu elements: the two-thread sweep differs from the "
                        "one-thread sweep\n",
                        sizes[k]);
                status = 1;
            } else {
                printf("eig: %4zu elements: banded on two threads (a Campbell job's chunks on "
                       "the 2 cores) %8.3f ms/speed wall, %.2fx one thread, the same bits\n",
                       sizes[k], tw2[k] * 1e3, tb[k] / tw2[k]);
            }
        }
        core_campbell_destroy(cb2);
        if (cbb && (sizes[k] == 32 || sizes[k] == 128 || sizes[k] == 512)) {
            double ta = 0, nop = 0, da = 0;
            if (be_arpack(m, w, cbb, &ta, &nop, &da) != 0)
                status = 1;
            else
                printf("eig: %4zu elements: ARPACK-NG dnaupd/dneupd (mode 3, the same operator by "
                       "dgbtrs, nev 24, ncv 49) %8.3f ms/speed CPU, %.0f OP per speed; ARPACK / "
                       "banded %.2f (CPU); max rel. wd difference %.1e\n",
                       sizes[k], ta * 1e3, nop, ta / tc[k], da);
        }
        if (sizes[k] >= 128) {
            if (be_reduced(m, 0.5 * top, &tred[k], &ttr[k]) != 0)
                status = 1;
            else
                printf("eig: %4zu elements: reduction (IRS, default masters, reduced M C G K) "
                       "%8.3f ms CPU, reduced transient (setup + 30 revolutions) %8.3f ms CPU\n",
                       sizes[k], tred[k] * 1e3, ttr[k] * 1e3);
        }
        if (sizes[k] == 2048) {
            /* the unbalance response on the same mesh: band LU per speed (target < 1 s) */
            core_unbalance *ub = NULL;
            core_err err;
            core_err_clear(&err);
            double t0 = bench_now();
            if (core_unbalance_create(m, w, BE_SPEEDS, &ub, &err) != CORE_OK ||
                core_unbalance_run_range(ub, 0, BE_SPEEDS, NULL, NULL, &err) != CORE_OK) {
                fprintf(stderr, "bench_eig: unbalance: %s\n", err.detail);
                status = 1;
            } else {
                printf("eig: unbalance response, %zu elements x %d speeds: %.3f s (target < 1 s)\n",
                       sizes[k], BE_SPEEDS, bench_now() - t0);
            }
            core_unbalance_destroy(ub);
        }
        fflush(stdout);
        core_campbell_destroy(cbb);
        core_model_destroy(m);
    }
    if (tb[2] > 0 && tb[4] > 0 && tc[2] > 0 && tc[4] > 0)
        printf("eig: banded growth t(2048)/t(128) = %.1f, CPU %.1f (linear 16, target <= 24); "
               "targets <= 2 ms/speed at 128 (one thread %.3f, two threads %.3f), <= 40 ms/speed "
               "at 2048 (one thread %.1f, two threads %.1f)\n",
               tb[4] / tb[2], tc[4] / tc[2], tb[2] * 1e3, tw2[2] * 1e3, tb[4] * 1e3, tw2[4] * 1e3);
    if (tred[3] > 0 && tred[4] > 0 && ttr[3] > 0 && ttr[4] > 0)
        printf("eig: growth t(2048)/t(512), both on band storage: reduction %.1f, reduced "
               "transient %.2f (linear 4; the integration does not depend on the mesh)\n",
               tred[4] / tred[3], ttr[4] / ttr[3]);
    api_unit_destroy(unit);
    free(json);
    return status;
}
