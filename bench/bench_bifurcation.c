/* bench/bench_bifurcation.c — paper F benchmark (issue 5 "Benchmark").
 *
 * 1. Bifurcation diagram of examples/kaplan_45mw.json reduced to paper F's 8 master DOFs
 *    (generator rotor node 1, turbine runner node 8; iterated IRS, 5 passes): 300 speeds from
 *    300 to 500 rpm (the first contact is near 400 rpm), 400 discarded + 200 collected
 *    revolutions per speed, continuation from the static equilibrium, split into two chunks
 *    (two independently warmed-up speed segments) run on two pthreads via api_job_run_chunk.
 *    Prints the total wall time (target < 60 s). BENCH_RUB_INTEGRATOR=dopri5 runs it with
 *    Dormand-Prince 5(4) instead of DOP853; BENCH_RUB_NO_DIAGRAM=1 skips it.
 * 2. One speed (BENCH_RUB_RPM, default 300 rpm: period 1 below contact, so the Poincare points
 *    are comparable between integrators) integrated by core_transient on the same reduced
 *    model, 600 revolutions from rest: DOP853 (median of 5 runs) and Dormand-Prince 5(4)
 *    (median of 3) at the benchmark's rtol / atol, and a DOP853 reference at rtol 1e-13; wall
 *    and thread CPU times, counters, each one's largest Poincare-point difference to the
 *    reference. Then the reduced matrices (M, C, G, K at that speed), the force data
 *    (unbalance amplitude, constant lateral force, contact data on the turbine DOFs), the
 *    tolerances, the three runs' Poincare points and times are written to the file named by
 *    $BENCH_RUB_EXPORT (when set) for bench/scipy_rub.py, which integrates the same equations
 *    with scipy's solve_ivp (DOP853, same rtol / atol) and at rtol 1e-12 (an independent
 *    reference), and prints the time ratios and every integrator's Poincare-point error.
 * Prints figures only; returns nonzero only when something could not be run. */
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/job.h"
#include "api/report.h"
#include "api/unit.h"
#include "bench/bench.h"
#include "core/contact.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/ode.h"
#include "core/reduce.h"
#include "core/transient.h"

#define BB_PI        3.14159265358979323846
#define BB_UNIT      "examples/kaplan_45mw.json"
#define BB_SPEEDS    300
#define BB_TRANSIENT 400
#define BB_SECTIONS  200
#define BB_RTOL      1e-8
#define BB_ATOL      1e-12

static double bb_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of this thread, s (robust against other processes on a shared machine). */
static double bb_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *bb_read(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long n = ftell(f);
        if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)n + 1)) != NULL) {
            *len = fread(buf, 1, (size_t)n, f);
            buf[*len] = '\0';
        }
    }
    fclose(f);
    return buf;
}

typedef struct bb_chunk {
    api_job *job;
    size_t k, n;
    core_code rc;
    core_err err;
} bb_chunk;

static void *bb_chunk_main(void *arg)
{
    bb_chunk *c = arg;
    core_err_clear(&c->err);
    c->rc = api_job_run_chunk(c->job, c->k, c->n, NULL, NULL, &c->err);
    return NULL;
}

/* Part 1: the diagram on two threads. */
static int bb_diagram(const char *unit, size_t len)
{
    char req[1024];
    const char *env_int = getenv("BENCH_RUB_INTEGRATOR"); /* "dopri5" for the method before */
    const char *integ = env_int && strcmp(env_int, "dopri5") == 0 ? "dopri5" : "dop853";
    snprintf(req, sizeof req,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 300, \"to\": 500, \"steps\": "
             "%d}, \"transient_revolutions\": %d, \"sections\": %d, \"initial\": \"static\","
             " \"model\": \"reduced\", \"reduction\": {\"method\": \"iterated_irs\","
             " \"iterations\": 5, \"masters\": {\"nodes\": [1, 8]}}, \"rtol\": %g, \"atol\": %g,"
             " \"parallel_segments\": true, \"integrator\": \"%s\"}",
             BB_SPEEDS, BB_TRANSIENT, BB_SECTIONS, BB_RTOL, BB_ATOL, integ);
    api_job *job = NULL;
    api_report rep;
    double t0 = bb_now();
    if (api_job_create(unit, len, req, strlen(req), &job, &rep, NULL) != CORE_OK) {
        printf("bifurcation: job refused: %s %s\n", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
        return 1;
    }
    size_t nc = api_job_max_chunks(job, 2);
    bb_chunk ch[2];
    pthread_t th[2];
    int started[2] = {0, 0}, status = 0;
    for (size_t k = 0; k < nc; k++) {
        ch[k].job = job;
        ch[k].k = k;
        ch[k].n = nc;
        ch[k].rc = CORE_E_INTERNAL;
        started[k] = pthread_create(&th[k], NULL, bb_chunk_main, &ch[k]) == 0;
        if (!started[k])
            bb_chunk_main(&ch[k]);
    }
    for (size_t k = 0; k < nc; k++) {
        if (started[k])
            pthread_join(th[k], NULL);
        if (ch[k].rc != CORE_OK) {
            printf("bifurcation: chunk %zu failed: %s %s\n", k, ch[k].err.where, ch[k].err.detail);
            status = 1;
        }
    }
    char *out = NULL;
    core_err err;
    core_err_clear(&err);
    if (!status && api_job_finish(job, &out, &err) != CORE_OK) {
        printf("bifurcation: finish failed: %s\n", err.detail);
        status = 1;
    }
    double t1 = bb_now();
    if (!status) {
        const char *fc = out ? strstr(out, "\"first_contact_speed_rpm\":") : NULL;
        printf("bifurcation: paper F reduced (8 DOF), %d speeds x (%d + %d) revolutions, %s, %zu "
               "chunks on %zu threads: %.2f s total (target < 60 s), %.2f ms per speed-rev; "
               "%.40s\n",
               BB_SPEEDS, BB_TRANSIENT, BB_SECTIONS, integ, nc, nc, t1 - t0,
               1e3 * (t1 - t0) * (double)nc / (BB_SPEEDS * (BB_TRANSIENT + BB_SECTIONS)),
               fc ? fc : "");
    }
    const char *save = getenv("BENCH_RUB_DIAGRAM_OUT"); /* the result document, for comparisons */
    if (!status && out && save && *save) {
        FILE *f = fopen(save, "w");
        if (f) {
            fputs(out, f);
            fclose(f);
        }
    }
    api_free(out);
    api_job_destroy(job);
    return status;
}

/* Writes n values to f, one line. */
static void bb_row(FILE *f, const char *name, const double *v, size_t n, size_t stride)
{
    fprintf(f, "%s", name);
    for (size_t i = 0; i < n; i++)
        fprintf(f, " %.17g", v[i * stride]);
    fprintf(f, "\n");
}

/* One core run of the comparison: integrator, tolerances; timed reps times (median). */
typedef struct bb_run {
    const char *name;
    core_ode_method method;
    double rtol, atol;
    int reps;
    double seconds, cpu; /* wall and thread CPU time, medians */
    size_t steps, n_rhs, impacts, n_sec, rejected, events;
    double *sec; /* n_sec x (t, x, y), malloc'd */
} bb_run;

static int bb_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bb_core_run(
    const core_model *m, core_reduce *rd, double w, const size_t *out, bb_run *run, core_err *err)
{
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = w;
    p.revolutions = BB_TRANSIENT + BB_SECTIONS;
    p.initial = CORE_TRANSIENT_REST;
    p.rtol = run->rtol;
    p.atol_disp = run->atol;
    p.n_out = 2;
    p.out_dofs = out;
    p.max_sections = BB_SECTIONS;
    p.integrator = run->method;
    core_transient *tr = NULL;
    double times[9], cpus[9];
    int reps = run->reps < 1 ? 1 : run->reps > 9 ? 9 : run->reps, status = 1;
    if (core_transient_create(m, rd, &p, &tr, err) != CORE_OK)
        goto done;
    for (int k = 0; k < reps; k++) {
        double t0 = bb_now(), c0 = bb_cpu();
        if (core_transient_run(tr, NULL, NULL, err) != CORE_OK)
            goto done;
        times[k] = bb_now() - t0;
        cpus[k] = bb_cpu() - c0;
    }
    qsort(times, (size_t)reps, sizeof *times, bb_cmp);
    qsort(cpus, (size_t)reps, sizeof *cpus, bb_cmp);
    run->seconds = times[reps / 2];
    run->cpu = cpus[reps / 2];
    const core_transient_result *r = core_transient_result_get(tr);
    run->steps = r->steps;
    run->n_rhs = r->n_rhs;
    run->impacts = r->impacts;
    run->rejected = r->rejected;
    run->events = r->events;
    run->n_sec = r->n_sections;
    run->sec = malloc((r->n_sections ? r->n_sections : 1) * 3 * sizeof *run->sec);
    if (!run->sec)
        goto done;
    for (size_t i = 0; i < r->n_sections; i++) {
        run->sec[3 * i] = r->section_t[i];
        run->sec[3 * i + 1] = r->section[4 * i];
        run->sec[3 * i + 2] = r->section[4 * i + 1];
    }
    status = 0;
done:
    core_transient_destroy(tr);
    return status;
}

/* Largest difference of the Poincare points (x, y) of a and b (the last common ones), m. */
static double bb_sec_diff(const bb_run *a, const bb_run *b)
{
    size_t k = a->n_sec < b->n_sec ? a->n_sec : b->n_sec;
    double d = 0.0;
    for (size_t i = 0; i < k; i++) {
        const double *pa = a->sec + 3 * (a->n_sec - k + i), *pb = b->sec + 3 * (b->n_sec - k + i);
        d = fmax(d, fmax(fabs(pa[1] - pb[1]), fabs(pa[2] - pb[2])));
    }
    return k ? d : NAN;
}

static void bb_export_run(FILE *f, const char *prefix, const bb_run *r)
{
    char name[64];
    snprintf(name, sizeof name, "%s_t", prefix);
    bb_row(f, name, r->sec, r->n_sec, 3);
    snprintf(name, sizeof name, "%s_x", prefix);
    bb_row(f, name, r->sec + 1, r->n_sec, 3);
    snprintf(name, sizeof name, "%s_y", prefix);
    bb_row(f, name, r->sec + 2, r->n_sec, 3);
    fprintf(f, "%s_seconds %.17g\n%s_cpu %.17g\n%s_rhs %zu\n%s_steps %zu\n", prefix, r->seconds,
            prefix, r->cpu, prefix, r->n_rhs, prefix, r->steps);
}

/* Part 2: one speed by the core (DOP853 and DOPRI5 at the benchmark tolerances, and a
 * reference at rtol BB_REF_RTOL), and the export. */
#define BB_REF_RTOL 1e-13
#define BB_REF_ATOL 1e-17
static int bb_one_speed(const char *unit, size_t len)
{
    const char *env_rpm = getenv("BENCH_RUB_RPM");
    const char *path = getenv("BENCH_RUB_EXPORT");
    double rpm = env_rpm ? atof(env_rpm) : 300.0, w = rpm * 2 * BB_PI / 60;
    api_unit *au = NULL;
    api_report rep;
    core_model *m = NULL;
    core_reduce *rd = NULL;
    double *scr = NULL, *Mr = NULL, *Cr = NULL, *Gr = NULL, *Kr = NULL, *v = NULL, *vr = NULL;
    double complex *F = NULL;
    unsigned char *mask = NULL;
    bb_run runs[3] = {
        {"DOP853", CORE_ODE_DOP853, BB_RTOL, BB_ATOL, 5, 0, 0, 0, 0, 0, 0, 0, 0, NULL},
        {"Dormand-Prince 5(4)", CORE_ODE_DOPRI5, BB_RTOL, BB_ATOL, 3, 0, 0, 0, 0, 0, 0, 0, 0, NULL},
        {"DOP853 reference", CORE_ODE_DOP853, BB_REF_RTOL, BB_REF_ATOL, 1, 0, 0, 0, 0, 0, 0, 0, 0,
         NULL}};
    int status = 1;
    core_err err;
    core_err_clear(&err);
    if (api_unit_parse(unit, len, &au, &rep) != CORE_OK ||
        core_model_create(api_unit_core(au), &m, &err) != CORE_OK)
        goto done;
    size_t n = core_model_n_dof(m), tn = core_model_turbine_node(m);
    size_t nodes[2] = {1, 8};
    scr = malloc(2 * n * n * sizeof *scr);
    mask = malloc(n);
    v = malloc(n * sizeof *v);
    vr = malloc(n * sizeof *vr);
    F = malloc(n * sizeof *F);
    if (!scr || !mask || !v || !vr || !F)
        goto done;
    /* the reduction of api/analysis/time/rub_job.c: T from M, K at the speed, iterated IRS, 5
     * passes */
    if (core_model_assemble(m, w, scr, NULL, NULL, scr + n * n, &err) != CORE_OK ||
        core_reduce_masters_nodes(m, 2, nodes, mask, &err) != CORE_OK ||
        core_reduce_create(n, mask, &rd, &err) != CORE_OK ||
        core_reduce_compute(rd, scr, scr + n * n, CORE_REDUCE_IRS, 5, &err) != CORE_OK)
        goto done;
    size_t nr = core_reduce_n_master(rd), jx = nr, jy = nr;
    for (size_t j = 0; j < nr; j++) {
        if (core_reduce_master(rd, j) == CORE_DOF_PER_NODE * tn)
            jx = j;
        if (core_reduce_master(rd, j) == CORE_DOF_PER_NODE * tn + 1)
            jy = j;
    }
    if (jx == nr || jy == nr)
        goto done;
    size_t out[2] = {CORE_DOF_PER_NODE * tn, CORE_DOF_PER_NODE * tn + 1};
    for (int k = 0; k < 3; k++)
        if (bb_core_run(m, rd, w, out, &runs[k], &err))
            goto done;
    const core_turbine *t = &core_model_unit(m)->turbine;
    double delta = t->clearance;
    for (int k = 0; k < 2; k++) {
        double e = bb_sec_diff(&runs[k], &runs[2]);
        printf("bifurcation one speed (%.1f rpm, reduced %zu DOF, %d revolutions from rest, core "
               "%s, rtol %g atol %g): %.4f s (median of %d; CPU %.4f s), %zu steps (%zu rejected, "
               "%zu cut at events), %zu rhs (%.0f ns CPU per rhs incl. steps), %zu impacts; "
               "Poincare error vs core rtol %g: %.2e delta\n",
               rpm, nr, BB_TRANSIENT + BB_SECTIONS, runs[k].name, BB_RTOL, BB_ATOL, runs[k].seconds,
               runs[k].reps, runs[k].cpu, runs[k].steps, runs[k].rejected, runs[k].events,
               runs[k].n_rhs, 1e9 * runs[k].cpu / (double)runs[k].n_rhs, runs[k].impacts,
               BB_REF_RTOL, e / delta);
    }
    printf("bifurcation one speed: DOP853 is %.1fx faster than Dormand-Prince 5(4) at the same "
           "tolerances (CPU time %.1fx)\n",
           runs[1].seconds / runs[0].seconds, runs[1].cpu / runs[0].cpu);
    status = 0;
    if (!path) {
        printf("bifurcation: BENCH_RUB_EXPORT not set, no export for the scipy comparison\n");
        goto done;
    }
    Mr = malloc(4 * nr * nr * sizeof *Mr);
    if (!Mr)
        goto done;
    Cr = Mr + nr * nr;
    Gr = Cr + nr * nr;
    Kr = Gr + nr * nr;
    status = 1;
    if (core_reduce_assemble(rd, m, w, scr, Mr, Cr, Gr, Kr, &err) != CORE_OK)
        goto done;
    FILE *f = fopen(path, "w");
    if (!f)
        goto done;
    fprintf(f, "n %zu\nomega %.17g\nrtol %.17g\natol_disp %.17g\natol_vel %.17g\n", nr, w, BB_RTOL,
            BB_ATOL, BB_ATOL * w);
    fprintf(f, "revolutions %d\nsections %d\nturbine %zu %zu\n", BB_TRANSIENT + BB_SECTIONS,
            BB_SECTIONS, jx, jy);
    fprintf(f, "contact %.17g %.17g %.17g %.17g %.17g\n", t->clearance, t->contact_stiffness,
            t->friction, t->radius, CORE_CONTACT_SLIP_SCALE_DEFAULT);
    bb_row(f, "M", Mr, nr * nr, 1);
    bb_row(f, "C", Cr, nr * nr, 1);
    bb_row(f, "G", Gr, nr * nr, 1);
    bb_row(f, "K", Kr, nr * nr, 1);
    core_model_unbalance_force(m, w, F);
    for (size_t i = 0; i < n; i++)
        v[i] = creal(F[i]);
    core_reduce_vector(rd, v, vr, NULL);
    bb_row(f, "Fre", vr, nr, 1);
    for (size_t i = 0; i < n; i++)
        v[i] = cimag(F[i]);
    core_reduce_vector(rd, v, vr, NULL);
    bb_row(f, "Fim", vr, nr, 1);
    memset(v, 0, n * sizeof *v);
    v[out[0]] = t->lateral_fx;
    v[out[1]] = t->lateral_fy;
    core_reduce_vector(rd, v, vr, NULL);
    bb_row(f, "F0", vr, nr, 1);
    fprintf(f, "ref_rtol %.17g\nref_atol %.17g\n", BB_REF_RTOL, BB_REF_ATOL);
    bb_export_run(f, "core", &runs[0]);
    bb_export_run(f, "core5", &runs[1]);
    bb_export_run(f, "coreref", &runs[2]);
    status = fclose(f) != 0;
done:
    if (status && err.detail[0])
        printf("bifurcation one speed: %s: %s\n", err.where, err.detail);
    for (int k = 0; k < 3; k++)
        free(runs[k].sec);
    core_reduce_destroy(rd);
    core_model_destroy(m);
    api_unit_destroy(au);
    free(scr);
    free(mask);
    free(v);
    free(vr);
    free(F);
    free(Mr);
    return status;
}

int bench_bifurcation(void)
{
    size_t len = 0;
    char *unit = bb_read(BB_UNIT, &len);
    if (!unit) {
        printf("bifurcation: cannot read %s\n", BB_UNIT);
        return 1;
    }
    int s = bb_one_speed(unit, len);
    const char *skip = getenv("BENCH_RUB_NO_DIAGRAM"); /* set: the one-speed comparison only */
    if (!skip || !*skip)
        s |= bb_diagram(unit, len);
    free(unit);
    return s;
}
