/* tests/api/test_paper_f.c — paper F (turbine rub on the discharge ring) on the 45 MW Kaplan
 * unit of examples/kaplan_45mw.json, reduced to paper F's 8 master DOFs (generator rotor node 1
 * and turbine runner node 8, 4 DOFs each; F §3 "reduced from 36 to 8").
 *
 * The unit is written here as JSON with the parameters of paper F Table 1 (masses, inertias,
 * bearings, kC = 1e11 N/m, mu = 0.2, delta = 1 mm, e = 0.2 mm) and the shaft chosen in
 * examples/README.md; each test scales or switches off what it needs (bearing damping,
 * cross-coupled stiffness, lateral force, clearance).
 *
 * The checks are independent of the simulation's own bookkeeping:
 *   energy balance   undamped, symmetric K, contact-free: the work of the unbalance force
 *                    (integrated here from the time series by parts) equals the kinetic +
 *                    potential energy (1/2 v'Mv + 1/2 q'Kq with the full M, K) at the end;
 *   reduced vs full  steady unbalance orbit of the reduced transient below the first critical
 *                    speed against the full model's linear unbalance_response;
 *   first contact    the bifurcation's first contact speed against the speed at which the
 *                    full model's linear unbalance orbit reaches the clearance;
 *   period 1         a contact-free steady state (synchronous orbit) classified period 1. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/unit.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/reduce.h"
#include "core/transient.h"
#include "tests/t.h"

#define PF_PI 3.14159265358979323846

/* Paper F unit as JSON: bearing damping scaled by cscale, cross-coupled bearing terms times
 * xscale, lateral force ft (N, +x), clearance delta (m). */
static void pf_unit(char *buf, size_t n, double cscale, double xscale, double ft, double delta)
{
    snprintf(
        buf, n,
        "{\"name\": \"paper F\", \"rated_speed_rpm\": 125,"
        " \"materials\": {\"steel\": {\"E\": 2.0e11, \"nu\": 0.3, \"rho\": 7850}},"
        " \"shaft\": {\"theory\": \"timoshenko\", \"sections\": ["
        "  {\"length\": 1.5, \"outer_diameter\": 1.0, \"inner_diameter\": 0.25,"
        "   \"material\": \"steel\", \"elements\": 1},"
        "  {\"length\": 2.0, \"outer_diameter\": 1.0, \"inner_diameter\": 0.25,"
        "   \"material\": \"steel\", \"elements\": 1},"
        "  {\"length\": 5.5, \"outer_diameter\": 0.8, \"inner_diameter\": 0.25,"
        "   \"material\": \"steel\", \"elements\": 5},"
        "  {\"length\": 1.5, \"outer_diameter\": 0.8, \"inner_diameter\": 0.25,"
        "   \"material\": \"steel\", \"elements\": 1}]},"
        " \"rigid_bodies\": ["
        "  {\"name\": \"generator rotor\", \"z\": 1.5, \"mass\": 175500, \"Jp\": 1523000,"
        "   \"Jt\": 700000},"
        "  {\"name\": \"thrust block\", \"z\": 3.5, \"mass\": 12230, \"Jp\": 6853,"
        "   \"Jt\": 3426},"
        "  {\"name\": \"turbine runner\", \"z\": 10.5, \"mass\": 65170, \"Jp\": 104800,"
        "   \"Jt\": 60060, \"unbalance\": {\"eccentricity\": 0.0002, \"phase_deg\": 0}}],"
        " \"bearings\": ["
        "  {\"name\": \"upper generator guide\", \"z\": 0.0,"
        "   \"k\": [[1.5e8, %.17g], [%.17g, 1.5e8]], \"c\": [[%.17g, %.17g], [%.17g, %.17g]]},"
        "  {\"name\": \"lower generator guide\", \"z\": 3.5,"
        "   \"k\": [[7.0e8, %.17g], [%.17g, 7.0e8]], \"c\": [[%.17g, %.17g], [%.17g, %.17g]]},"
        "  {\"name\": \"turbine guide\", \"z\": 9.0,"
        "   \"k\": [[3.0e8, %.17g], [%.17g, 3.0e8]], \"c\": [[%.17g, %.17g], [%.17g, %.17g]]}],"
        " \"turbine\": {\"z\": 10.5, \"radius\": 2.3, \"clearance\": %.17g,"
        "  \"contact_stiffness\": 1.0e11, \"friction\": 0.2,"
        "  \"lateral_force\": {\"x\": %.17g, \"y\": 0}}}",
        5.0e5 * xscale, -5.0e5 * xscale, 3.0e6 * cscale, 5.0e3 * cscale * xscale,
        -5.0e3 * cscale * xscale, 3.0e6 * cscale, 7.0e6 * xscale, -7.0e6 * xscale, 2.0e6 * cscale,
        4.0e4 * cscale * xscale, -4.0e4 * cscale * xscale, 2.0e6 * cscale, 1.7e7 * xscale,
        -1.7e7 * xscale, 1.0e6 * cscale, 1.0e4 * cscale * xscale, -1.0e4 * cscale * xscale,
        1.0e6 * cscale, delta, ft);
}

static const char PF_REDUCED[] = "\"model\": \"reduced\", \"reduction\": {\"method\": "
                                 "\"iterated_irs\", \"iterations\": 5, \"masters\": "
                                 "{\"nodes\": [1, 8]}}";

/* Create, run in one chunk, finish: the parsed result (cJSON_Delete) or NULL. */
static cJSON *pf_analyze(const char *unit, const char *req)
{
    api_job *job = NULL;
    api_report rep;
    if (api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) != CORE_OK) {
        t_fail(__FILE__, __LINE__, "api_job_create", "%s: %s", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
        return NULL;
    }
    core_err err;
    core_err_clear(&err);
    char *out = NULL;
    if (api_job_run_chunk(job, 0, 1, NULL, NULL, &err) != CORE_OK ||
        api_job_finish(job, &out, &err) != CORE_OK)
        t_fail(__FILE__, __LINE__, "api_job", "%s: %s", err.where, err.detail);
    api_job_destroy(job);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    api_free(out);
    return doc;
}

static double pf_num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const cJSON *pf_obj(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

static double pf_at(const cJSON *arr, int i)
{
    const cJSON *v = cJSON_GetArrayItem(arr, i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Undamped (no bearing damping, no proportional damping), symmetric stiffness (no cross
 * coupling), no lateral force and a 50 mm clearance (never touched), from rest at 200 rpm for
 * 8 revolutions on the reduced model. Energy balance: E(t_end) - E(0) = W with E = 1/2 v'Mv +
 * 1/2 q'Kq (full M, K; q = T q_r, v = T q_r', so this is the reduced system's energy) and the
 * work W = int f(t) . v dt of the unbalance force f = Re(F e^{iwt}) (the gyroscopic force
 * w G v does no work, G skew). By parts W = f(t_end) . q(t_end) - int f'(t) . q dt, which needs
 * only the displacement time series of the unbalanced DOFs: Simpson's rule on 3201 dense
 * output samples. */
T_TEST(paperf_energy_balance_undamped)
{
    char unit[8192];
    pf_unit(unit, sizeof unit, 0.0, 0.0, 0.0, 0.05);
    api_unit *au = NULL;
    api_report rep;
    core_model *m = NULL;
    core_reduce *rd = NULL;
    core_transient *tr = NULL;
    double *M = NULL, *K = NULL, *q = NULL, *v = NULL;
    double complex *F = NULL;
    unsigned char *mask = NULL;
    T_CHECK_EQ(api_unit_parse(unit, strlen(unit), &au, &rep), CORE_OK);
    if (!au)
        return;
    T_CHECK_EQ(core_model_create(api_unit_core(au), &m, NULL), CORE_OK);
    if (!m)
        goto done;
    size_t n = core_model_n_dof(m);
    T_CHECK_EQ(n, 36); /* F Fig. 2: 9 nodes, 36 DOFs */
    M = core_malloc(n * n * sizeof *M);
    K = core_malloc(n * n * sizeof *K);
    q = core_malloc(n * sizeof *q);
    v = core_malloc(n * sizeof *v);
    F = core_malloc(n * sizeof *F);
    mask = core_malloc(n);
    if (!M || !K || !q || !v || !F || !mask)
        goto done;
    double w = 200.0 * 2 * PF_PI / 60;
    T_CHECK_EQ(core_model_assemble(m, w, M, NULL, NULL, K, NULL), CORE_OK);
    size_t nodes[2] = {1, 8};
    T_CHECK_EQ(core_reduce_masters_nodes(m, 2, nodes, mask, NULL), CORE_OK);
    T_CHECK_EQ(core_reduce_create(n, mask, &rd, NULL), CORE_OK);
    if (!rd)
        goto done;
    T_CHECK_EQ(core_reduce_n_master(rd), 8);
    T_CHECK_EQ(core_reduce_compute(rd, M, K, CORE_REDUCE_IRS, 5, NULL), CORE_OK);
    core_model_unbalance_force(m, w, F);
    /* the only unbalance is the runner's: m e w^2 on x (and -i on y) of node 8, DOFs 32, 33 */
    for (size_t i = 0; i < n; i++)
        if (i != 32 && i != 33)
            T_CHECK_EQ(cabs(F[i]), 0.0);
    T_CHECK_REL(cabs(F[32]), 65170 * 0.0002 * w * w, 1e-12);
    core_transient_params p;
    core_transient_params_default(&p);
    size_t out[2] = {32, 33};
    double revs = 8;
    p.omega = w;
    p.revolutions = revs;
    p.initial = CORE_TRANSIENT_REST;
    p.rtol = 1e-10;
    p.atol_disp = 1e-15;
    p.n_out = 2;
    p.out_dofs = out;
    p.n_samples = 3201;
    p.series_revolutions = 0; /* the whole run */
    p.summary_revolutions = 4;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_transient_create(m, rd, &p, &tr, &err), CORE_OK);
    if (!tr)
        goto done;
    T_CHECK_EQ(core_transient_run(tr, NULL, NULL, &err), CORE_OK);
    const core_transient_result *r = core_transient_result_get(tr);
    T_CHECK_EQ(r->n_samples, p.n_samples);
    T_CHECK_EQ(r->impacts, 0);
    if (r->n_samples != p.n_samples)
        goto done;
    core_transient_state(tr, q, v);
    double ek = 0, ep = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            ek += 0.5 * v[i] * M[i + j * n] * v[j];
            ep += 0.5 * q[i] * K[i + j * n] * q[j];
        }
    /* W by parts; Simpson on the equally spaced samples (t_0 = 0, q(0) = 0) */
    double t_end = r->sample_t[r->n_samples - 1], h = t_end / (double)(r->n_samples - 1);
    T_CHECK_ABS(r->sample_t[0], 0.0, 1e-15);
    T_CHECK_REL(t_end, revs * 2 * PF_PI / w, 1e-13);
    double integral = 0, boundary = 0;
    for (size_t s = 0; s < r->n_samples; s++) {
        double t = r->sample_t[s];
        double complex e = cexp(I * w * t);
        double fdot = 0;
        for (int j = 0; j < 2; j++)
            fdot += creal(I * w * F[out[j]] * e) * r->sample_q[s * 2 + (size_t)j];
        double wt = (s == 0 || s + 1 == r->n_samples) ? 1 : (s % 2 ? 4 : 2);
        integral += wt * fdot;
        if (s + 1 == r->n_samples)
            for (int j = 0; j < 2; j++)
                boundary += creal(F[out[j]] * e) * r->sample_q[s * 2 + (size_t)j];
    }
    integral *= h / 3;
    double work = boundary - integral;
    printf("note energy: kinetic %.6e J, potential %.6e J, unbalance work %.6e J\n", ek, ep, work);
    T_CHECK(ek + ep > 0.05); /* 0.1 J of a 25 t-m^2 system: far above round-off */
    T_CHECK_REL(ek + ep, work, 1e-6);
    /* the series end agrees with the final state */
    T_CHECK_REL(r->sample_q[(r->n_samples - 1) * 2], q[32], 1e-9);
done:
    core_transient_destroy(tr);
    core_reduce_destroy(rd);
    core_model_destroy(m);
    api_unit_destroy(au);
    core_free(M);
    core_free(K);
    core_free(q);
    core_free(v);
    core_free(F);
    core_free(mask);
}

/* Full-model linear unbalance orbit semi-major axis of the runner (node 8) at the speeds of
 * req (unbalance_response), into a[] (n entries). Returns 0 on success. */
static int pf_full_major(const char *unit, const char *req, double *a, int n)
{
    cJSON *d = pf_analyze(unit, req);
    if (!d)
        return -1;
    const cJSON *pt = cJSON_GetArrayItem(pf_obj(d, "points"), 0);
    const cJSON *maj = pf_obj(pt, "major");
    int ok = cJSON_GetArraySize(maj) == n && (int)pf_num(pt, "node") == 8;
    for (int i = 0; ok && i < n; i++)
        a[i] = pf_at(maj, i);
    cJSON_Delete(d);
    return ok ? 0 : -1;
}

/* Below the first critical speed (the runner's unbalance response peaks near 450 rpm on this
 * unit; 260 rpm is well below): the reduced model's transient steady orbit (nominal damping, no
 * lateral force, no contact: max radius over the last 20 revolutions = the orbit's semi-major
 * axis) against the full model's linear unbalance_response. The reduction costs < 0.6 % in the
 * natural frequencies here (examples/README.md), so 0.3 % on the amplitude. */
T_TEST(paperf_reduced_vs_full_unbalance)
{
    char unit[8192], req[1024];
    pf_unit(unit, sizeof unit, 1.0, 1.0, 0.0, 0.05);
    double rpm = 260;
    double full2[2] = {NAN, NAN};
    snprintf(req, sizeof req,
             "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 250, \"to\": %.17g,"
             " \"steps\": 2}, \"nodes\": [\"turbine runner\"]}",
             rpm);
    T_CHECK_EQ(pf_full_major(unit, req, full2, 2), 0);
    double full = full2[1];
    snprintf(req, sizeof req,
             "{\"type\": \"transient\", \"speed_rpm\": %.17g, \"revolutions\": 120,"
             " \"initial\": \"rest\", %s, \"points\": [\"turbine runner\"],"
             " \"summary_revolutions\": 20, \"output_points\": 50}",
             rpm, PF_REDUCED);
    cJSON *d = pf_analyze(unit, req);
    T_CHECK(d != NULL);
    if (!d)
        return;
    const cJSON *s = pf_obj(d, "summary");
    double rmax = pf_num(s, "radius_max");
    printf("note reduced transient %.6e m vs full linear %.6e m (rel %.2e)\n", rmax, full,
           rmax / full - 1);
    T_CHECK(full > 5e-5); /* tens of micrometres: a real response */
    T_CHECK_REL(rmax, full, 3e-3);
    T_CHECK_EQ(pf_num(s, "max_contact_force"), 0.0);
    cJSON_Delete(d);
}

/* First contact (nominal unit but no lateral force, so the orbit is centred and touches when
 * its semi-major axis reaches delta = 1 mm): the full model's linear unbalance response gives
 * the speed where the major axis crosses delta (linear interpolation on a 1 rpm grid); the
 * bifurcation of the reduced model (continuation upwards, 2 rpm steps, short runs) must report
 * its first contact within two steps plus the reduction's frequency error (~0.6 %). */
T_TEST(paperf_first_contact_vs_linear)
{
    char unit[8192], req[2048];
    pf_unit(unit, sizeof unit, 1.0, 1.0, 0.0, 0.001);
    enum { NG = 41 };
    double a[NG];
    snprintf(req, sizeof req,
             "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 390, \"to\": 430,"
             " \"steps\": %d}, \"nodes\": [\"turbine runner\"]}",
             NG);
    T_CHECK_EQ(pf_full_major(unit, req, a, NG), 0);
    double est = NAN;
    for (int i = 0; i + 1 < NG && isnan(est); i++)
        if (a[i] < 0.001 && a[i + 1] >= 0.001)
            est = 390 + i + (0.001 - a[i]) / (a[i + 1] - a[i]);
    T_CHECK(!isnan(est));
    if (isnan(est))
        return;
    snprintf(req, sizeof req,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 400, \"to\": 430,"
             " \"steps\": 16}, \"transient_revolutions\": 60, \"sections\": 8,"
             " \"initial\": \"rest\", %s}",
             PF_REDUCED);
    cJSON *d = pf_analyze(unit, req);
    T_CHECK(d != NULL);
    if (!d)
        return;
    double first = pf_num(d, "first_contact_speed_rpm");
    printf("note first contact: bifurcation %.1f rpm, linear estimate %.2f rpm\n", first, est);
    T_CHECK(fabs(first - est) <= 2 * 2.0 + 0.006 * est);
    /* below it no contact force, from it on contact */
    const cJSON *sp = pf_obj(d, "speeds");
    for (int i = 0; i < 16; i++) {
        const cJSON *s = cJSON_GetArrayItem(sp, i);
        double rpm = 400 + 2.0 * i;
        if (rpm < first)
            T_CHECK_EQ(pf_num(s, "max_contact_force"), 0.0);
        else if (rpm == first)
            T_CHECK(pf_num(s, "max_contact_force") > 0);
    }
    cJSON_Delete(d);
}

/* Nominal paper F unit (fT = 55 kN, delta = 1 mm) at 250 and 300 rpm, below the first contact:
 * the motion is the static offset plus the synchronous unbalance orbit, i.e. one point per
 * revolution at the unbalance phase: period 1, all sections equal, no contact; the section's
 * x is the static offset + Re of the orbit, so |x| / delta < 1. */
T_TEST(paperf_period1_detected)
{
    char unit[8192], req[2048];
    pf_unit(unit, sizeof unit, 1.0, 1.0, 55000.0, 0.001);
    snprintf(req, sizeof req,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 250, \"to\": 300,"
             " \"steps\": 2}, \"transient_revolutions\": 80, \"sections\": 30,"
             " \"initial\": \"static\", %s}",
             PF_REDUCED);
    cJSON *d = pf_analyze(unit, req);
    T_CHECK(d != NULL);
    if (!d)
        return;
    T_CHECK(cJSON_IsNull(pf_obj(d, "first_contact_speed_rpm")));
    for (int i = 0; i < 2; i++) {
        const cJSON *s = cJSON_GetArrayItem(pf_obj(d, "speeds"), i);
        T_CHECK_EQ(pf_num(s, "period"), 1);
        T_CHECK_EQ(pf_num(s, "max_contact_force"), 0.0);
        const cJSON *x = pf_obj(pf_obj(s, "poincare"), "x");
        const cJSON *y = pf_obj(pf_obj(s, "poincare"), "y");
        int np = cJSON_GetArraySize(x);
        T_CHECK_EQ(np, 30);
        for (int k = 1; k < np; k++) {
            T_CHECK_ABS(pf_at(x, k), pf_at(x, 0), 1e-5);
            T_CHECK_ABS(pf_at(y, k), pf_at(y, 0), 1e-5);
        }
        T_CHECK(fabs(pf_at(x, 0)) < 1 && pf_at(x, 0) > 0); /* pushed towards +x by fT */
    }
    cJSON_Delete(d);
}

/* ---- run-up ramp (core_transient_params.omega_end) -------------------------------------- */

/* Rub-free Jeffcott rotor of tests/api/test_rub_job.c (docs/benchmarks.md §3.1: k = 368264.47 N/m,
 * m = 5 kg, a rigid disk at the bearing with a massless free stub, so the disk's x obeys
 * m x'' + c x' + k x = f exactly) run up linearly from 0.6 to 1.4 wn over 150 revolutions,
 * zeta = 0.02, e = 23.7 um, clearance 1 m (no contact). Independent solution: the same ODE
 * with the unbalance force of a spin-accelerating disk, m e (phi'^2 cos phi + phi'' sin phi)
 * (phi = w0 t + alpha t^2 / 2), integrated here by classical RK4 with 400 steps per
 * revolution; the core's x(t) must match it. Physics (closed-form direction, e.g. Genta,
 * Dynamics of Rotating Systems §4.9): passing the critical speed during a run-up, the peak
 * comes later than wn (at a higher speed) and lower than the steady peak e / (2 zeta). */
static void
ramp_rhs(double t, const double *y, double *f, double w0, double al, double wn, double z, double e)
{
    double ph = t * (w0 + 0.5 * al * t), w = w0 + al * t;
    f[0] = y[1];
    f[1] = e * (w * w * cos(ph) + al * sin(ph)) - 2 * z * wn * y[1] - wn * wn * y[0];
}

T_TEST(paperf_runup_ramp_jeffcott)
{
    const double k = 368264.47, m = 5.0, z = 0.02, e = 23.7e-6, wn = sqrt(k / m);
    char unit[2048];
    snprintf(unit, sizeof unit,
             "{\"name\": \"Jeffcott\","
             " \"materials\": {\"massless\": {\"E\": 2.0e11, \"nu\": 0.3, \"rho\": 0}},"
             " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": ["
             "   {\"length\": 0.1, \"outer_diameter\": 0.01, \"material\": \"massless\","
             "    \"elements\": 1}]},"
             " \"rigid_bodies\": [{\"name\": \"disk\", \"z\": 0, \"mass\": 5, \"Jp\": 0,"
             "   \"Jt\": 0.01, \"unbalance\": {\"eccentricity\": %.17g, \"phase_deg\": 0}}],"
             " \"bearings\": [{\"name\": \"support\", \"z\": 0,"
             "   \"k\": [[%.17g, 0], [0, %.17g]], \"c\": [[%.17g, 0], [0, %.17g]]}],"
             " \"turbine\": {\"z\": 0, \"radius\": 0.05, \"clearance\": 1.0,"
             "   \"contact_stiffness\": 1e7, \"friction\": 0.1}}",
             e, k, k, 2 * z * sqrt(k * m), 2 * z * sqrt(k * m));
    api_unit *au = NULL;
    api_report rep;
    core_model *mo = NULL;
    core_transient *tr = NULL;
    T_CHECK_EQ(api_unit_parse(unit, strlen(unit), &au, &rep), CORE_OK);
    if (!au)
        return;
    T_CHECK_EQ(core_model_create(api_unit_core(au), &mo, NULL), CORE_OK);
    if (!mo)
        goto done;
    double w0 = 0.6 * wn, w1 = 1.4 * wn, revs = 150;
    double t_end = 4 * PF_PI * revs / (w0 + w1), al = (w1 - w0) / t_end;
    core_transient_params p;
    core_transient_params_default(&p);
    size_t out[1] = {0}; /* disk x */
    p.omega = w0;
    p.omega_end = w1;
    p.revolutions = revs;
    p.rtol = 1e-10;
    p.atol_disp = 1e-14;
    p.n_out = 1;
    p.out_dofs = out;
    p.n_samples = 3001;
    p.series_revolutions = 0;
    p.summary_revolutions = 10;
    p.max_sections = 200;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_transient_create(mo, NULL, &p, &tr, &err), CORE_OK);
    if (!tr)
        goto done;
    T_CHECK_EQ(core_transient_run(tr, NULL, NULL, &err), CORE_OK);
    const core_transient_result *r = core_transient_result_get(tr);
    T_CHECK_REL(r->t_end, t_end, 1e-13);
    T_CHECK_EQ(r->n_samples, 3001);
    /* sections at phase 2 pi k: t_k from the quadratic, the 150th at the end */
    T_CHECK_EQ(r->n_sections, 150);
    if (r->n_sections == 150) {
        double tk = r->section_t[49], phk = tk * (w0 + 0.5 * al * tk);
        T_CHECK_REL(phk, 2 * PF_PI * 50, 1e-12);
        T_CHECK_REL(r->section_t[149], t_end, 1e-12);
    }
    /* RK4 reference at the sample times */
    double y[2] = {0, 0}, t = 0, h = 2 * PF_PI / w1 / 400, maxdiff = 0, maxref = 0;
    double peak = 0, t_peak = 0;
    for (size_t s = 0; s < r->n_samples; s++) {
        double ts = r->sample_t[s];
        while (t < ts) {
            double hh = ts - t < h ? ts - t : h, k1[2], k2[2], k3[2], k4[2], yt[2];
            ramp_rhs(t, y, k1, w0, al, wn, z, e);
            for (int i = 0; i < 2; i++)
                yt[i] = y[i] + 0.5 * hh * k1[i];
            ramp_rhs(t + 0.5 * hh, yt, k2, w0, al, wn, z, e);
            for (int i = 0; i < 2; i++)
                yt[i] = y[i] + 0.5 * hh * k2[i];
            ramp_rhs(t + 0.5 * hh, yt, k3, w0, al, wn, z, e);
            for (int i = 0; i < 2; i++)
                yt[i] = y[i] + hh * k3[i];
            ramp_rhs(t + hh, yt, k4, w0, al, wn, z, e);
            for (int i = 0; i < 2; i++)
                y[i] += hh / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
            t += hh;
        }
        double d = fabs(r->sample_q[s] - y[0]);
        maxdiff = d > maxdiff ? d : maxdiff;
        maxref = fabs(y[0]) > maxref ? fabs(y[0]) : maxref;
        if (r->sample_radius[s] > peak) {
            peak = r->sample_radius[s];
            t_peak = ts;
        }
    }
    double w_peak = w0 + al * t_peak;
    printf("note run-up: peak %.3f e at %.4f wn (steady peak %.3f e at wn); |core - RK4| %.2e "
           "of %.2e m\n",
           peak / e, w_peak / wn, 1 / (2 * z), maxdiff, maxref);
    T_CHECK(maxdiff <= 1e-6 * maxref);
    T_CHECK(w_peak > wn && w_peak < 1.1 * wn); /* later than the critical speed */
    T_CHECK(peak < 1 / (2 * z) * e && peak > 0.5 / (2 * z) * e);
    /* a run-down has its peak below wn */
    p.omega = w1;
    p.omega_end = w0;
    core_transient_destroy(tr);
    tr = NULL;
    T_CHECK_EQ(core_transient_create(mo, NULL, &p, &tr, &err), CORE_OK);
    if (!tr)
        goto done;
    T_CHECK_EQ(core_transient_run(tr, NULL, NULL, &err), CORE_OK);
    r = core_transient_result_get(tr);
    peak = 0;
    /* skip the start-up transient from rest at 1.4 wn (first 20 % of the run) */
    for (size_t s = r->n_samples / 5; s < r->n_samples; s++)
        if (r->sample_radius[s] > peak) {
            peak = r->sample_radius[s];
            t_peak = r->sample_t[s];
        }
    w_peak = w1 - al * t_peak;
    printf("note run-down: peak %.3f e at %.4f wn\n", peak / e, w_peak / wn);
    T_CHECK(w_peak < wn && w_peak > 0.9 * wn);
    /* a negative end speed is refused */
    p.omega_end = -1;
    core_transient_destroy(tr);
    tr = NULL;
    T_CHECK_EQ(core_transient_create(mo, NULL, &p, &tr, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "speed_end");
done:
    core_transient_destroy(tr);
    core_model_destroy(mo);
    api_unit_destroy(au);
}

/* The ramp through the API: "speed_end_rpm" of a transient. The paper F unit (reduced) run up
 * from 250 to 330 rpm, below contact: the runner orbit grows with the speed, so the last 20
 * revolutions (near 330 rpm) reach beyond the constant-speed 250 rpm orbit; a non-positive end
 * speed is refused with its pointer. */
T_TEST(paperf_runup_request)
{
    char unit[8192], req[1024];
    pf_unit(unit, sizeof unit, 1.0, 1.0, 0.0, 0.05);
    double r_const = NAN, r_ramp = NAN;
    for (int ramp = 0; ramp < 2; ramp++) {
        snprintf(req, sizeof req,
                 "{\"type\": \"transient\", \"speed_rpm\": 250, %s \"revolutions\": 120,"
                 " \"initial\": \"rest\", %s, \"points\": [\"turbine runner\"],"
                 " \"summary_revolutions\": 10, \"output_points\": 20}",
                 ramp ? "\"speed_end_rpm\": 330," : "", PF_REDUCED);
        cJSON *d = pf_analyze(unit, req);
        T_CHECK(d != NULL);
        if (!d)
            return;
        double rm = pf_num(pf_obj(d, "summary"), "radius_max");
        if (ramp)
            r_ramp = rm;
        else
            r_const = rm;
        cJSON_Delete(d);
    }
    printf("note run-up 250 -> 330 rpm: last-10-revolution orbit %.3e m vs %.3e m at 250 rpm\n",
           r_ramp, r_const);
    T_CHECK(r_ramp > 1.3 * r_const);
    api_job *job = NULL;
    api_report rep;
    const char *bad = "{\"type\": \"transient\", \"speed_rpm\": 250, \"speed_end_rpm\": -3}";
    T_CHECK(api_job_create(unit, strlen(unit), bad, strlen(bad), &job, &rep, NULL) != CORE_OK);
    T_CHECK(rep.n >= 1 && strcmp(rep.errors[0].where, "/speed_end_rpm") == 0);
    api_job_destroy(job);
}
