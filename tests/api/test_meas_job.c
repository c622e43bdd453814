/* tests/api/test_meas_job.c — the measurement analyses through api_job
 * (api/analysis/measurement/meas_job.c): bearing_load, spectrum, shaft_loads,
 * bearing_identification on synthetic records made here from known loads, plus their plots, tables
 * and error paths.
 *
 * Forward model of a bracket (independent of core/measure.c): n equal pin-jointed spokes of
 * axial stiffness E A / L at phi_i = phi_0 + 2 pi i / n hold a rigid hub. By the direct
 * stiffness method K = (E A / L) sum e_i e_i^T = (n E A / (2 L)) I for equal spacing, so a
 * bearing load F moves the hub by u = 2 L F / (n E A) and shortens spoke i by u . e_i:
 *   eps_i = -(2 / (n E A)) (F . e_i).
 * Apparent strain (A eq 3) = that + pre-load p_i + thermal strain theta(t) (read also by the
 * temperature-compensation gauge) + 50 Hz pick-up common to all gauges + noise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/measurement.h"
#include "api/plot.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define TPI 6.283185307179586477
#define DEG (TPI / 360.0)

/* Unit with bearings "upper" and "lower" and a 5-blade turbine (paper A: 10.4 Hz blade
 * passing at 2.08 Hz running speed). */
static const char unit_json[] =
    "{\"name\":\"Porsi-like\",\"rated_speed_rpm\":125,\"materials\":{\"s\":{\"E\":2.06e11,"
    "\"nu\":0.29,\"rho\":7850}},\"shaft\":{\"sections\":[{\"length\":6.0,\"outer_diameter\":"
    "0.7,\"inner_diameter\":0.2,\"material\":\"s\",\"elements\":4}]},\"bearings\":[{\"name\":"
    "\"upper\",\"z\":0.5,\"k\":[[1e9,0],[0,1e9]],\"c\":[[0,0],[0,0]]},{\"name\":\"lower\","
    "\"z\":5.5,\"k\":[[1e9,0],[0,1e9]],\"c\":[[0,0],[0,0]]}],\"turbine\":{\"z\":6.0,"
    "\"radius\":1.5,\"clearance\":0.001,\"contact_stiffness\":1e10,\"friction\":0.1,"
    "\"blades\":5}}";

/* deterministic noise in [-1, 1] */
static double rnd(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

static cJSON *channel(cJSON *arr,
                      const char *name,
                      const char *kind,
                      const char *bearing,
                      double angle,
                      double e,
                      double area,
                      const double *v,
                      size_t n)
{
    cJSON *c = cJSON_CreateObject();
    cJSON_AddItemToArray(arr, c);
    cJSON_AddStringToObject(c, "name", name);
    cJSON_AddStringToObject(c, "kind", kind);
    if (bearing)
        cJSON_AddStringToObject(c, "bearing", bearing);
    if (isfinite(angle))
        cJSON_AddNumberToObject(c, "angle_deg", angle);
    if (e > 0)
        cJSON_AddNumberToObject(c, "E", e);
    if (area > 0)
        cJSON_AddNumberToObject(c, "area", area);
    cJSON_AddItemToObject(c, "samples", cJSON_CreateDoubleArray(v, (int)n));
    return c;
}

static cJSON *record(const char *title, double fs, double rpm)
{
    cJSON *r = cJSON_CreateObject();
    cJSON_AddStringToObject(r, "title", title);
    cJSON_AddNumberToObject(r, "sample_rate_hz", fs);
    cJSON_AddNumberToObject(r, "speed_rpm", rpm);
    cJSON_AddArrayToObject(r, "channels");
    return r;
}

/* Porsi upper bracket (A): 12 spokes, A = 25 040 mm^2, E = 206 GPa. */
#define NSP   12
#define SP_A  0.02504
#define SP_E  2.06e11
#define FS    200.0
#define NSAMP 6000 /* 30 s */
#define RPM   125.0
#define F0X   23850.0
#define F0Y   (-11200.0)
#define F1    7300.0 /* rotating 1x load, forward, phase 0.4 rad */
#define P1    0.4
#define FROPE 2100.0 /* vortex rope, x only, 0.65 Hz (A Fig 4) */
#define FBP   1500.0 /* blade passing, x only */

static double preload(size_t i)
{
    /* strain of the assembled bracket: uniform, a dipole part (an off-centre hub) and scatter */
    double phi = (15.0 + 30.0 * (double)i) * DEG;
    return 1.2e-5 + 3.1e-5 * cos(phi - 40 * DEG) + 0.8e-5 * sin(1.7 * (double)i + 0.3);
}

/* Operating record (with_temp: include the compensation gauge) and the standstill reference. */
static cJSON *porsi_record(int with_temp, int standstill)
{
    size_t n = standstill ? 2000 : NSAMP;
    cJSON *r = record(standstill ? "standstill" : "125 rpm, 10 MW", FS, standstill ? 0 : RPM);
    cJSON *arr = cJSON_GetObjectItem(r, "channels");
    double *v = malloc(n * sizeof *v), *th = malloc(n * sizeof *th);
    unsigned long seed = standstill ? 77 : 12345;
    double w = TPI * RPM / 60.0;
    for (size_t j = 0; j < n; j++) {
        double t = (double)j / FS;
        /* thermal strain: drifting during operation, constant at standstill */
        th[j] = standstill ? 1.4e-6 : 4.0e-6 + 2.5e-6 * t / 30.0;
    }
    for (size_t i = 0; i < NSP; i++) {
        double phi = 15.0 + 30.0 * (double)i;
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / FS, fx = 0, fy = 0;
            if (!standstill) {
                fx = F0X + F1 * cos(w * t + P1) + FROPE * cos(TPI * 0.65 * t) +
                     FBP * cos(5 * w * t + 1.1);
                fy = F0Y + F1 * sin(w * t + P1);
            }
            double eps = -(2.0 / (NSP * SP_E * SP_A)) * (fx * cos(phi * DEG) + fy * sin(phi * DEG));
            v[j] = eps + preload(i) + th[j] + 3e-7 * sin(TPI * 50 * t + 0.2) + 2e-8 * rnd(&seed);
        }
        char name[16];
        snprintf(name, sizeof name, "s%zu", i);
        channel(arr, name, "spoke_strain", "upper", phi, SP_E, SP_A, v, n);
    }
    if (with_temp)
        channel(arr, "t_upper", "temperature_strain", "upper", NAN, 0, 0, th, n);
    free(v);
    free(th);
    return r;
}

/* Run request (with the records inline) on unit_json; the parsed result or NULL. */
static cJSON *run(cJSON *req, core_code *code)
{
    char *text = cJSON_PrintUnformatted(req);
    api_job *job = NULL;
    api_report rep;
    core_err e;
    char *res = NULL;
    cJSON *out = NULL;
    core_err_clear(&e);
    core_code rc =
        api_job_create(unit_json, strlen(unit_json), text, strlen(text), &job, &rep, NULL);
    if (rc == CORE_OK)
        rc = api_job_run_chunk(job, 0, api_job_max_chunks(job, 4), NULL, NULL, &e);
    if (rc == CORE_OK)
        rc = api_job_finish(job, &res, &e);
    if (rc == CORE_OK)
        out = cJSON_Parse(res);
    else if (rep.n)
        printf("  job refused: %s: %s\n", rep.errors[0].where, rep.errors[0].detail);
    else
        printf("  job failed: %s\n", e.detail);
    if (code)
        *code = rc;
    api_free(res);
    api_job_destroy(job);
    cJSON_free(text);
    return out;
}

static double jn(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItem(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const cJSON *dyn(const cJSON *b, const char *label)
{
    const cJSON *d;
    cJSON_ArrayForEach(d, cJSON_GetObjectItem(b, "dynamic"))
    {
        const cJSON *l = cJSON_GetObjectItem(d, "label");
        if (cJSON_IsString(l) && strcmp(l->valuestring, label) == 0)
            return d;
    }
    return NULL;
}

static cJSON *load_request(int with_temp, int with_ref)
{
    cJSON *q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "bearing_load");
    cJSON_AddItemToObject(q, "measurement", porsi_record(with_temp, 0));
    if (with_ref)
        cJSON_AddItemToObject(q, "reference", porsi_record(with_temp, 1));
    return q;
}

T_TEST(meas_job_bearing_load_recovers_static_and_dynamic_load)
{
    cJSON *q = load_request(1, 1);
    cJSON_AddItemToObject(q, "bandpass", cJSON_Parse("{\"from_hz\":1.8,\"to_hz\":2.4}"));
    cJSON *r = run(q, NULL);
    T_CHECK(r != NULL);
    const cJSON *b = r ? cJSON_GetArrayItem(cJSON_GetObjectItem(r, "bearings"), 0) : NULL;
    T_CHECK(b != NULL);
    if (b) {
        const cJSON *m = cJSON_GetObjectItem(b, "mean");
        /* static load: the time mean of F (the harmonics average out over 30 s to < 0.1 %) */
        T_CHECK_REL(jn(m, "x"), F0X, 2e-3);
        T_CHECK_REL(jn(m, "y"), F0Y, 4e-3);
        T_CHECK_REL(jn(b, "mean_magnitude"), hypot(F0X, F0Y), 2e-3);
        T_CHECK_ABS(jn(b, "mean_direction_deg"), atan2(F0Y, F0X) / DEG, 0.2);
        T_CHECK(cJSON_IsTrue(cJSON_GetObjectItem(b, "preload_compensated")));
        T_CHECK(cJSON_IsTrue(cJSON_GetObjectItem(b, "temperature_compensated")));
        /* 1x: x = F1 cos(w t + P1), y = F1 sin(w t + P1) = F1 cos(w t + P1 - 90 deg) */
        const cJSON *d = dyn(b, "1x");
        T_CHECK(d != NULL);
        T_CHECK_REL(jn(d, "freq_hz"), RPM / 60.0, 1e-12);
        T_CHECK_REL(jn(cJSON_GetObjectItem(d, "x"), "amp"), F1, 1e-2);
        T_CHECK_REL(jn(cJSON_GetObjectItem(d, "y"), "amp"), F1, 1e-2);
        T_CHECK_ABS(jn(cJSON_GetObjectItem(d, "x"), "phase_deg"), P1 / DEG, 0.5);
        T_CHECK_ABS(jn(cJSON_GetObjectItem(d, "y"), "phase_deg"), P1 / DEG - 90.0, 0.5);
        d = dyn(b, "blade_passing");
        T_CHECK(d != NULL);
        T_CHECK_REL(jn(d, "freq_hz"), 5 * RPM / 60.0, 1e-12);
        T_CHECK_REL(jn(cJSON_GetObjectItem(d, "x"), "amp"), FBP, 2e-2);
        /* band-passed 1.8-2.4 Hz: the rotating 1x load alone, std = F1 / sqrt 2 per axis */
        const cJSON *band = cJSON_GetObjectItem(b, "band");
        T_CHECK_REL(jn(cJSON_GetObjectItem(band, "std"), "x"), F1 / sqrt(2.0), 3e-2);
        T_CHECK_REL(jn(cJSON_GetObjectItem(band, "std"), "y"), F1 / sqrt(2.0), 3e-2);
        /* the orbit is that circle: radius F1 */
        const cJSON *ox = cJSON_GetObjectItem(cJSON_GetObjectItem(b, "orbit"), "x");
        const cJSON *oy = cJSON_GetObjectItem(cJSON_GetObjectItem(b, "orbit"), "y");
        T_CHECK(cJSON_GetArraySize(ox) > 100 && cJSON_GetArraySize(ox) == cJSON_GetArraySize(oy));
        int mid = cJSON_GetArraySize(ox) / 2;
        T_CHECK_REL(hypot(cJSON_GetArrayItem(ox, mid)->valuedouble,
                          cJSON_GetArrayItem(oy, mid)->valuedouble),
                    F1, 5e-2);
    }
    /* plots and table render from the result */
    char *rt = r ? cJSON_PrintUnformatted(r) : NULL, *svg = NULL, *csv = NULL;
    core_err e;
    if (rt) {
        T_CHECK_EQ(api_plot_svg("bearing_load", rt, strlen(rt), unit_json, strlen(unit_json),
                                "load-orbit", 0, &svg, &e),
                   CORE_OK);
        T_CHECK(svg && strstr(svg, "<svg") && strstr(svg, "upper"));
        api_free(svg);
        svg = NULL;
        T_CHECK_EQ(api_plot_svg("bearing_load", rt, strlen(rt), NULL, 0, "load-time", 0, &svg, &e),
                   CORE_OK);
        T_CHECK(svg && strstr(svg, "polyline"));
        api_free(svg);
        T_CHECK_EQ(api_result_csv("bearing_load", rt, strlen(rt), &csv, &e), CORE_OK);
        T_CHECK(csv && strncmp(csv, "bearing,mean_x_N", 16) == 0 && strstr(csv, "upper,"));
        api_free(csv);
        svg = NULL;
        T_CHECK(api_plot_svg("bearing_load", rt, strlen(rt), NULL, 0, "spectrum", 0, &svg, &e) !=
                CORE_OK);
    }
    cJSON_free(rt);
    cJSON_Delete(r);
    cJSON_Delete(q);
}

T_TEST(meas_job_bearing_load_without_compensation_is_wrong)
{
    /* A: the pre-load of the spokes dwarfs the bearing load; without the standstill
     * reference the static load is the pre-load's (here > 10 times the true one) */
    cJSON *q = load_request(1, 0);
    cJSON *r = run(q, NULL);
    const cJSON *b = r ? cJSON_GetArrayItem(cJSON_GetObjectItem(r, "bearings"), 0) : NULL;
    T_CHECK(b != NULL);
    double want = 0, wx = 0, wy = 0; /* the pre-load's apparent load, computed here */
    for (size_t i = 0; i < NSP; i++) {
        double phi = (15.0 + 30.0 * (double)i) * DEG;
        wx += -SP_E * SP_A * preload(i) * cos(phi);
        wy += -SP_E * SP_A * preload(i) * sin(phi);
    }
    want = hypot(F0X + wx, F0Y + wy);
    if (b) {
        T_CHECK(!cJSON_IsTrue(cJSON_GetObjectItem(b, "preload_compensated")));
        T_CHECK_REL(jn(b, "mean_magnitude"), want, 5e-3);
        T_CHECK(fabs(jn(b, "mean_magnitude") - hypot(F0X, F0Y)) > 10 * hypot(F0X, F0Y));
        /* the dynamic load does not need the reference */
        T_CHECK_REL(jn(cJSON_GetObjectItem(dyn(b, "1x"), "x"), "amp"), F1, 1e-2);
    }
    cJSON_Delete(r);
    cJSON_Delete(q);
    /* without the temperature gauge (reference present) the drift of theta(t) stays in the
     * strains; equal spacing cancels a common thermal strain (sum e_i = 0, A eq 3), so the
     * static load is still right here — the gauge matters for unequal brackets */
    q = load_request(0, 1);
    r = run(q, NULL);
    b = r ? cJSON_GetArrayItem(cJSON_GetObjectItem(r, "bearings"), 0) : NULL;
    T_CHECK(b != NULL);
    if (b) {
        T_CHECK(!cJSON_IsTrue(cJSON_GetObjectItem(b, "temperature_compensated")));
        T_CHECK_REL(jn(cJSON_GetObjectItem(b, "mean"), "x"), F0X, 2e-3);
    }
    cJSON_Delete(r);
    cJSON_Delete(q);
}

static const cJSON *peak(const cJSON *spec, const char *label)
{
    const cJSON *p;
    cJSON_ArrayForEach(p, cJSON_GetObjectItem(spec, "peaks"))
    {
        const cJSON *l = cJSON_GetObjectItem(p, "label");
        if (cJSON_IsString(l) && strcmp(l->valuestring, label) == 0)
            return p;
    }
    return NULL;
}

T_TEST(meas_job_spectrum_labels_peaks)
{
    cJSON *q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "spectrum");
    cJSON_AddItemToObject(q, "measurement", porsi_record(1, 0));
    cJSON_AddItemToObject(q, "reference", porsi_record(1, 1));
    cJSON_AddItemToObject(q, "channels", cJSON_Parse("[\"s3\"]"));
    cJSON_AddItemToObject(q, "bearings", cJSON_Parse("[\"upper\"]"));
    cJSON *r = run(q, NULL);
    T_CHECK(r != NULL);
    const cJSON *sp = r ? cJSON_GetObjectItem(r, "spectra") : NULL;
    T_CHECK_EQ(cJSON_GetArraySize(sp), 3); /* s3, upper fx, upper fy */
    const cJSON *s3 = cJSON_GetArrayItem(sp, 0), *fx = cJSON_GetArrayItem(sp, 1);
    double df = r ? jn(r, "df_hz") : NAN;
    T_CHECK_REL(df, FS / 4096.0, 1e-12);
    /* the spoke gauge sees the 50 Hz pick-up (A: removed by the 30 Hz low-pass) */
    const cJSON *p = peak(s3, "mains");
    T_CHECK(p != NULL);
    T_CHECK_ABS(jn(p, "freq_hz"), 50.0, 0.2 * df);
    T_CHECK_REL(jn(p, "amp"), 3e-7, 2e-2);
    /* the derived load: vortex rope 0.65 Hz, 1x 2.083 Hz, blade passing 10.42 Hz (A Fig 4);
     * the common-mode pick-up cancels in the sum over equally spaced spokes */
    p = peak(fx, "vortex_rope");
    T_CHECK(p != NULL);
    T_CHECK_ABS(jn(p, "freq_hz"), 0.65, 0.2 * df);
    T_CHECK_REL(jn(p, "amp"), FROPE, 5e-2);
    p = peak(fx, "1x");
    T_CHECK(p != NULL);
    T_CHECK_ABS(jn(p, "freq_hz"), RPM / 60.0, 0.2 * df);
    T_CHECK_REL(jn(p, "amp"), F1, 2e-2);
    p = peak(fx, "blade_passing");
    T_CHECK(p != NULL);
    T_CHECK_ABS(jn(p, "freq_hz"), 5 * RPM / 60.0, 0.2 * df);
    T_CHECK_REL(jn(p, "amp"), FBP, 2e-2);
    T_CHECK(peak(fx, "mains") == NULL);
    char *rt = r ? cJSON_PrintUnformatted(r) : NULL, *svg = NULL, *csv = NULL;
    core_err e;
    if (rt) {
        T_CHECK_EQ(api_plot_svg("spectrum", rt, strlen(rt), NULL, 0, "spectrum", 0, &svg, &e),
                   CORE_OK);
        T_CHECK(svg && strstr(svg, "blade_passing") && strstr(svg, "vortex_rope"));
        api_free(svg);
        T_CHECK_EQ(api_result_csv("spectrum", rt, strlen(rt), &csv, &e), CORE_OK);
        T_CHECK(csv && strncmp(csv, "freq_hz,s3,upper fx,upper fy\r\n", 30) == 0);
        api_free(csv);
    }
    cJSON_free(rt);
    cJSON_Delete(r);
    cJSON_Delete(q);
}

T_TEST(meas_job_shaft_loads_match_t42_45)
{
    /* T 42–45 evaluated by hand for ro = 0.35 m, ri = 0.1 m, E = 206 GPa, nu = 0.29 */
    const double ro = 0.35, ri = 0.1, E = 2.06e11, nu = 0.29, rpm = 125.0;
    const double eax = 3.1e-5, ev = 4.7e-5, eb = 2.3e-5;
    size_t n = 400;
    double *a = malloc(n * sizeof *a), *v = malloc(n * sizeof *v), *bx = malloc(n * sizeof *bx),
           *by = malloc(n * sizeof *by);
    double w = TPI * rpm / 60.0, fs = 100.0;
    for (size_t j = 0; j < n; j++) {
        double t = (double)j / fs;
        a[j] = eax;
        v[j] = ev;
        bx[j] = eb * cos(w * t); /* the gauges rotate with the shaft through a steady moment */
        by[j] = eb * sin(w * t);
    }
    cJSON *m = record("telemetry", fs, rpm), *arr = cJSON_GetObjectItem(m, "channels");
    channel(arr, "ax", "shaft_strain_axial", NULL, NAN, 0, 0, a, n);
    channel(arr, "tor", "shaft_strain_torsion", NULL, NAN, 0, 0, v, n);
    channel(arr, "bx", "shaft_strain_bending", NULL, 0, 0, 0, bx, n);
    channel(arr, "by", "shaft_strain_bending", NULL, 90, 0, 0, by, n);
    cJSON *q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "shaft_loads");
    cJSON_AddItemToObject(q, "measurement", m);
    cJSON_AddItemToObject(
        q, "section",
        cJSON_Parse("{\"outer_radius\":0.35,\"inner_radius\":0.1,\"E\":2.06e11,\"nu\":0.29}"));
    cJSON *r = run(q, NULL);
    T_CHECK(r != NULL);
    double A = (TPI / 2) * (ro * ro - ri * ri), J4 = (TPI / 2) * (pow(ro, 4) - pow(ri, 4));
    double fax = eax * E * A;                      /* T 42 */
    double mv = ev * E * J4 / (2 * ro * (1 + nu)); /* T 43 */
    double mb = E * J4 * eb / (4 * ro);            /* T 44 */
    double sigma = ro * mb / (J4 / 4);             /* sigma = c M / I, |M| = mb */
    if (r) {
        T_CHECK_REL(jn(cJSON_GetObjectItem(r, "axial_force"), "mean"), fax, 1e-12);
        T_CHECK_REL(jn(cJSON_GetObjectItem(r, "torque"), "mean"), mv, 1e-12);
        T_CHECK_REL(jn(cJSON_GetObjectItem(r, "bending_moment_x"), "max"), mb, 1e-3);
        T_CHECK_REL(jn(cJSON_GetObjectItem(r, "bending_stress"), "mean"), sigma, 1e-12);
        T_CHECK_REL(sigma, E * eb, 1e-12); /* c M / I = E eps for a bending strain */
        T_CHECK_REL(jn(cJSON_GetObjectItem(r, "power"), "mean"), mv * w, 1e-12); /* T 45 */
    }
    char *rt = r ? cJSON_PrintUnformatted(r) : NULL, *csv = NULL, *svg = NULL;
    core_err e;
    if (rt) {
        T_CHECK_EQ(api_result_csv("shaft_loads", rt, strlen(rt), &csv, &e), CORE_OK);
        T_CHECK(csv && strstr(csv, "\r\ntorque,"));
        api_free(csv);
        T_CHECK(api_plot_svg("shaft_loads", rt, strlen(rt), NULL, 0, "spectrum", 0, &svg, &e) !=
                CORE_OK);
    }
    cJSON_free(rt);
    cJSON_Delete(r);
    cJSON_Delete(q);
    /* the default section is the unit's first one: same ro, ri, E, nu = E / 2G - 1 */
    q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "shaft_loads");
    m = record("telemetry", fs, rpm);
    channel(cJSON_GetObjectItem(m, "channels"), "ax", "shaft_strain_axial", NULL, NAN, 0, 0, a, n);
    cJSON_AddItemToObject(q, "measurement", m);
    r = run(q, NULL);
    T_CHECK(r != NULL);
    if (r) {
        T_CHECK_REL(jn(cJSON_GetObjectItem(r, "axial_force"), "mean"), fax, 1e-12);
        T_CHECK(cJSON_GetObjectItem(r, "torque") == NULL);
    }
    cJSON_Delete(r);
    cJSON_Delete(q);
    free(a);
    free(v);
    free(bx);
    free(by);
}

/* Paper C's Porjus unit: 18 spokes, A = 27 300 mm^2, 83.3 rpm. An isotropic bearing
 * f = k u + c u' with a non-repeating orbit (1x, 0.37x and 2.7x parts), so rows one
 * revolution apart are independent. */
T_TEST(meas_job_identification_recovers_k_c)
{
    const double k = 2.385e8, c = 1.7e6, rpm = 83.3, fs = 500.0, A = 0.0273, E = 2.06e11;
    const size_t n = 6000, ns = 18;
    const double amp[3] = {1.0e-4, 4.0e-5, 2.0e-5}, ord[3] = {1.0, 0.37, 2.7},
                 ph[3] = {0.0, 0.3, 1.0};
    double w = TPI * rpm / 60.0;
    double *v = malloc(n * sizeof *v), *fx = malloc(n * sizeof *fx), *fy = malloc(n * sizeof *fy),
           *ux = malloc(n * sizeof *ux), *uy = malloc(n * sizeof *uy);
    for (size_t j = 0; j < n; j++) {
        double t = (double)j / fs, vx = 0, vy = 0;
        ux[j] = uy[j] = 0;
        for (int h = 0; h < 3; h++) {
            double a = ord[h] * w * t + ph[h];
            ux[j] += amp[h] * cos(a);
            uy[j] += amp[h] * sin(a);
            vx += -amp[h] * ord[h] * w * sin(a);
            vy += amp[h] * ord[h] * w * cos(a);
        }
        fx[j] = k * ux[j] + c * vx;
        fy[j] = k * uy[j] + c * vy;
    }
    cJSON *m = record("Porjus 83.3 rpm", fs, rpm), *arr = cJSON_GetObjectItem(m, "channels");
    for (size_t i = 0; i < ns; i++) {
        double phi = 20.0 * (double)i;
        for (size_t j = 0; j < n; j++)
            v[j] =
                -(2.0 / ((double)ns * E * A)) * (fx[j] * cos(phi * DEG) + fy[j] * sin(phi * DEG));
        char name[16];
        snprintf(name, sizeof name, "g%zu", i);
        channel(arr, name, "spoke_strain", "lower", phi, E, A, v, n);
    }
    /* probes at 30 and 120 degrees read the projections u . e */
    for (size_t j = 0; j < n; j++)
        v[j] = ux[j] * cos(30 * DEG) + uy[j] * sin(30 * DEG);
    channel(arr, "p30", "displacement", "lower", 30, 0, 0, v, n);
    for (size_t j = 0; j < n; j++)
        v[j] = ux[j] * cos(120 * DEG) + uy[j] * sin(120 * DEG);
    channel(arr, "p120", "displacement", "lower", 120, 0, 0, v, n);
    cJSON *q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "bearing_identification");
    cJSON_AddStringToObject(q, "bearing", "lower");
    cJSON_AddNumberToObject(q, "stride", 7);
    cJSON_AddItemToObject(q, "measurement", m);
    cJSON *r = run(q, NULL);
    T_CHECK(r != NULL);
    if (r) {
        /* velocity by central differences: error (w h)^2 / 6 < 4e-4 at 2.7x; the 8 Hz low-pass
         * acts on force and displacement alike */
        T_CHECK_REL(jn(r, "k"), k, 5e-3);
        T_CHECK_REL(jn(r, "c"), c, 2e-2);
        T_CHECK(jn(r, "accepted_fraction") > 0.5);
        T_CHECK_REL(jn(r, "samples_per_rev"), fs * 60.0 / rpm, 1e-12);
        const cJSON *po = cJSON_GetObjectItem(r, "polar");
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItem(po, "k")), 144);
        T_CHECK_REL(cJSON_GetArrayItem(cJSON_GetObjectItem(po, "angle_deg"), 0)->valuedouble, 1.25,
                    1e-12);
    }
    char *rt = r ? cJSON_PrintUnformatted(r) : NULL, *svg = NULL, *csv = NULL;
    core_err e;
    if (rt) {
        T_CHECK_EQ(api_plot_svg("bearing_identification", rt, strlen(rt), NULL, 0, "identification",
                                0, &svg, &e),
                   CORE_OK);
        T_CHECK(svg && strstr(svg, "stiffness") && strstr(svg, "damping"));
        /* no example has an identification: its layout is checked here (test_plot_layout.c) */
        T_CHECK_EQ(t_svg_text_overlaps(svg, 0, 0, 0, NULL, 0), 0);
        api_free(svg);
        T_CHECK_EQ(api_result_csv("bearing_identification", rt, strlen(rt), &csv, &e), CORE_OK);
        T_CHECK(csv && strncmp(csv, "angle_deg,k_N_per_m", 19) == 0);
        api_free(csv);
    }
    cJSON_free(rt);
    cJSON_Delete(r);
    cJSON_Delete(q);
    free(v);
    free(fx);
    free(fy);
    free(ux);
    free(uy);
}

/* Refusal of a request: the first error's pointer. */
static void refused(const char *req, const char *pointer, core_code code)
{
    api_job *job = NULL;
    api_report rep;
    core_code rc = api_job_create(unit_json, strlen(unit_json), req, strlen(req), &job, &rep, NULL);
    T_CHECK_EQ(rc, code);
    T_CHECK(job == NULL);
    T_CHECK(rep.n >= 1);
    int found = 0;
    for (size_t i = 0; i < rep.n; i++)
        found |= strcmp(rep.errors[i].where, pointer) == 0;
    if (!found)
        printf("  want %s, first %s: %s\n", pointer, rep.n ? rep.errors[0].where : "-",
               rep.n ? rep.errors[0].detail : "-");
    T_CHECK(found);
    api_job_destroy(job);
}

#define REC                                                                                        \
    "{\"title\":\"r\",\"sample_rate_hz\":100,\"speed_rpm\":125,\"channels\":[{\"name\":\"a\","     \
    "\"kind\":\"spoke_strain\",\"bearing\":\"upper\",\"angle_deg\":0,\"E\":2e11,\"area\":0.02,"    \
    "\"samples\":[1e-6,2e-6,3e-6,4e-6]}]}"

T_TEST(meas_job_request_errors)
{
    refused("{\"type\":\"bearing_load\"}", "/measurement", API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"measurement_id\":3}", "/measurement_id", API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"measurement_id\":3,\"measurement\":" REC "}",
            "/measurement_id", API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"measurement\":{\"title\":\"r\"}}",
            "/measurement/sample_rate_hz", API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"lowpass_hz\":60,\"measurement\":" REC "}", "/lowpass_hz",
            API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"bogus\":1,\"measurement\":" REC "}", "/bogus",
            API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"bearings\":[\"lower\"],\"measurement\":" REC "}",
            "/bearings/0", API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"bearings\":[\"nope\"],\"measurement\":" REC "}",
            "/bearings/0", API_E_SCHEMA);
    refused("{\"type\":\"bearing_load\",\"bandpass\":{\"from_hz\":3,\"to_hz\":2},"
            "\"measurement\":" REC "}",
            "/bandpass/to_hz", API_E_SCHEMA);
    refused("{\"type\":\"spectrum\",\"channels\":[\"zz\"],\"measurement\":" REC "}", "/channels/0",
            API_E_SCHEMA);
    refused("{\"type\":\"spectrum\",\"segment\":64,\"measurement\":" REC "}", "/segment",
            API_E_SCHEMA);
    refused("{\"type\":\"bearing_identification\",\"measurement\":" REC "}", "/bearing",
            API_E_SCHEMA);
    refused("{\"type\":\"bearing_identification\",\"bearing\":\"lower\",\"measurement\":" REC "}",
            "/bearing", API_E_SCHEMA);
    refused("{\"type\":\"shaft_loads\",\"section\":{\"outer_radius\":0.3,\"inner_radius\":0.4,"
            "\"E\":2e11,\"nu\":0.3},\"measurement\":" REC "}",
            "/section/inner_radius", API_E_SCHEMA);
    refused("{\"type\":\"spectrum\",\"measurement\":" REC, "", API_E_SYNTAX);
    refused("{\"type\":\"bearing_load\",\"measurement\":" REC ",\"reference\":{\"title\":"
            "\"ref\",\"sample_rate_hz\":100,\"channels\":[{\"name\":\"b\",\"kind\":"
            "\"keyphasor\",\"samples\":[0,0]}]}}",
            "/reference/channels", API_E_SCHEMA);

    /* run-time failures: no shaft channels; no probes; record shorter than the filter */
    const char *fail[] = {
        "{\"type\":\"shaft_loads\",\"measurement\":" REC "}",
        "{\"type\":\"bearing_identification\",\"bearing\":\"upper\",\"lowpass_hz\":0,"
        "\"measurement\":" REC "}",
        "{\"type\":\"bearing_load\",\"lowpass_hz\":20,\"measurement\":" REC "}",
    };
    for (size_t i = 0; i < 3; i++) {
        cJSON *q = cJSON_Parse(fail[i]);
        core_code rc = CORE_OK;
        cJSON *r = run(q, &rc);
        T_CHECK(r == NULL);
        T_CHECK(rc != CORE_OK);
        cJSON_Delete(r);
        cJSON_Delete(q);
    }
}

T_TEST(meas_job_identification_rejects_synchronous_orbit)
{
    /* C Fig 7: a purely synchronous orbit repeats every revolution, the stacked rows are
     * equal and every set ill-conditioned: no k, c (CORE_E_SINGULAR) rather than garbage */
    const size_t n = 2000;
    const double fs = 200.0, rpm = 120.0, w = TPI * rpm / 60.0;
    double *v = malloc(n * sizeof *v);
    cJSON *m = record("sync", fs, rpm), *arr = cJSON_GetObjectItem(m, "channels");
    for (size_t i = 0; i < 8; i++) {
        double phi = 45.0 * (double)i;
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / fs, fx = 1e5 * cos(w * t), fy = 1e5 * sin(w * t);
            v[j] = -(2.0 / (8 * 2e11 * 0.02)) * (fx * cos(phi * DEG) + fy * sin(phi * DEG));
        }
        char name[8];
        snprintf(name, sizeof name, "g%zu", i);
        channel(arr, name, "spoke_strain", "upper", phi, 2e11, 0.02, v, n);
    }
    for (int p = 0; p < 2; p++) {
        for (size_t j = 0; j < n; j++)
            v[j] = 1e-4 * cos(w * (double)j / fs - p * TPI / 4);
        channel(arr, p ? "py" : "px", "displacement", "upper", p ? 90 : 0, 0, 0, v, n);
    }
    cJSON *q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "bearing_identification");
    cJSON_AddStringToObject(q, "bearing", "upper");
    cJSON_AddItemToObject(q, "measurement", m);
    core_code rc = CORE_OK;
    cJSON *r = run(q, &rc);
    T_CHECK(r == NULL);
    T_CHECK_EQ(rc, CORE_E_SINGULAR);
    cJSON_Delete(q);
    free(v);
}

/* A small record with every kind of channel, for the fault-injection sweep. */
static cJSON *small_record(void)
{
    const size_t n = 300;
    const double fs = 100.0, w = TPI * 120 / 60.0;
    double v[300];
    cJSON *m = record("small", fs, 120), *arr = cJSON_GetObjectItem(m, "channels");
    for (size_t i = 0; i < 4; i++) {
        double phi = 90.0 * (double)i;
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / fs;
            double fx = 2e4 + 5e3 * cos(w * t) + 1e3 * cos(0.31 * w * t);
            double fy = 5e3 * sin(w * t) + 7e2 * sin(2.3 * w * t);
            v[j] = -(2.0 / (4 * 2e11 * 0.02)) * (fx * cos(phi * DEG) + fy * sin(phi * DEG)) + 1e-6;
        }
        char name[8];
        snprintf(name, sizeof name, "g%zu", i);
        channel(arr, name, "spoke_strain", "upper", phi, 2e11, 0.02, v, n);
    }
    for (size_t j = 0; j < n; j++)
        v[j] = 1e-6;
    channel(arr, "tmp", "temperature_strain", "upper", NAN, 0, 0, v, n);
    for (int p = 0; p < 2; p++) {
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / fs;
            v[j] = 1e-4 * cos(w * t - p * TPI / 4) + 3e-5 * cos(0.31 * w * t - p * TPI / 4) +
                   2e-5 * cos(2.3 * w * t - p * TPI / 4);
        }
        channel(arr, p ? "py" : "px", "displacement", "upper", p ? 90 : 0, 0, 0, v, n);
    }
    for (size_t j = 0; j < n; j++)
        v[j] = 3e-5 + 1e-6 * sin(w * (double)j / fs);
    channel(arr, "ax", "shaft_strain_axial", NULL, NAN, 0, 0, v, n);
    channel(arr, "tv", "shaft_strain_torsion", NULL, NAN, 0, 0, v, n);
    channel(arr, "bx", "shaft_strain_bending", NULL, 0, 0, 0, v, n);
    channel(arr, "by", "shaft_strain_bending", NULL, 90, 0, 0, v, n);
    for (size_t j = 0; j < n; j++)
        v[j] = fmod((double)j, 50.0) < 3 ? 5.0 : 0.0; /* one mark per revolution (50 samples) */
    channel(arr, "kp", "keyphasor", NULL, NAN, 0, 0, v, n);
    return m;
}

T_TEST(meas_job_out_of_memory_everywhere)
{
    /* every core allocation of parse, create, run and finish fails in turn: NOMEM, no leak */
    static const char *const types[] = {
        "{\"type\":\"bearing_load\",\"bandpass\":{\"from_hz\":1.5,\"to_hz\":2.5}}",
        "{\"type\":\"spectrum\",\"bearings\":[\"upper\"],\"segment\":128}",
        "{\"type\":\"shaft_loads\"}",
        "{\"type\":\"bearing_identification\",\"bearing\":\"upper\",\"stride\":5}"};
    for (size_t t = 0; t < 4; t++) {
        cJSON *q = cJSON_Parse(types[t]);
        cJSON_AddItemToObject(q, "measurement", small_record());
        if (t == 0)
            cJSON_AddItemToObject(q, "reference", small_record());
        char *text = cJSON_PrintUnformatted(q);
        T_CHECK(t_job_oom(unit_json, text, NULL, NULL, 1, 400) > 0);
        cJSON_free(text);
        cJSON_Delete(q);
    }
}
