/* tests/api/test_tfig4.c — T Fig 4 (Gustavsson 2008, T §2.3) through api_job:
 * the 12-pad generator guide bearing of examples/generator_tilting_pad.json (D 1.1 m, L 0.3 m,
 * offset 0.6, arc 26 deg, load 30 kN at 150 rpm growing as Omega^2; clearance 0.25 mm and
 * eta 0.028 Pa s chosen, examples/README.md), its coefficients over 25 ... 300 rpm with the
 * added-mass fit, and the "bearing-layout" plot.
 *
 * The thesis prints Fig 4 as curves only, so the numbers asserted are the figure's trends
 * (b-d) made quantitative by laws of the isoviscous Reynolds equation that need no solver:
 *  - the film force is eta Omega times a function of the journal position (Reynolds is linear
 *    in eta Omega), so with the same eta Omega and the same load the equilibrium is the same
 *    and, with J = 0, Z(w) = eta Omega zbar(w / Omega): K = eta Omega kbar, C = eta cbar,
 *    M = (eta / Omega) mbar. Doubling eta and halving Omega keeps eps, K; doubles C;
 *    quadruples M.
 *  - at light load (eps -> 0) kbar, cbar, mbar tend to constants: K ∝ Omega, C constant,
 *    M ∝ 1 / Omega.
 *  - with the load growing as Omega^2 the Sommerfeld number falls as 1 / Omega, eps rises and
 *    K rises faster than Omega (Fig 4 b), C rises (Fig 4 c).
 *  - 12 symmetric pads without pad inertia, load (+x) between pads 12 and 1 (pivots at
 *    15 + 30 k deg), symmetric about the load line: kxy = kyx = 0, cxy = cyx = 0
 *    (docs/benchmarks.md §5.1). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "core/bearing_tilt.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define TF4_PI   3.14159265358979323846
#define TF4_UNIT "../../examples/generator_tilting_pad.json"
#define TF4_NAME "upper generator guide (T Fig 4)"
#define TF4_N    12
#define TF4_REQ                                                                                    \
    "{\"type\":\"bearing_coefficients\",\"bearing\":\"" TF4_NAME "\",\"frequency_dependent\":"     \
    "true,\"speed_rpm\":{\"from\":25,\"to\":300,\"steps\":12}}"

static char *tf4_run(const char *unit, const char *req)
{
    return t_job_run(unit, req, 2, 0, NULL);
}

/* The first bearing object of a bearing_coefficients result. */
static const cJSON *tf4_bearing(const cJSON *doc)
{
    return cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "bearings"), 0);
}

static double tf4_mat(const cJSON *b, const char *key, int i, int r, int c)
{
    const cJSON *m = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(b, key), i);
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetArrayItem(m, r), c);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double tf4_at(const cJSON *b, const char *key, int i)
{
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(b, key), i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The example unit with the first bearing's viscosity and load reference speed replaced. */
static char *tf4_variant(const char *unit, double viscosity, double at_rpm)
{
    cJSON *root = cJSON_Parse(unit);
    cJSON *g = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "bearings"), 0), "geometry");
    cJSON *ld = cJSON_GetObjectItemCaseSensitive(g, "load");
    char *out = NULL;
    if (g && ld) {
        cJSON_SetNumberValue(cJSON_GetObjectItemCaseSensitive(g, "viscosity"), viscosity);
        cJSON_SetNumberValue(cJSON_GetObjectItemCaseSensitive(ld, "at_speed_rpm"), at_rpm);
        out = cJSON_PrintUnformatted(root);
    }
    cJSON_Delete(root);
    return out;
}

T_TEST(tfig4_trends_b_to_d)
{
    size_t len = 0;
    char *unit = t_read_data(TF4_UNIT, &len);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    char *out = tf4_run(unit, TF4_REQ);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *b = tf4_bearing(doc);
    T_CHECK(b != NULL);
    if (!b)
        goto done;
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(b, "k")), TF4_N);
    /* speeds 25, 50, ..., 300 rpm: index i is (i + 1) 25 rpm; the load is 30 kN (rpm/150)^2 */
    T_CHECK_REL(tf4_at(b, "speed_rpm", 5), 150.0, 1e-12);
    {
        const cJSON *l5 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(b, "load"), 5);
        T_CHECK_REL(cJSON_GetArrayItem(l5, 0)->valuedouble, 30000.0, 1e-12);
        const cJSON *l11 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(b, "load"), 11);
        T_CHECK_REL(cJSON_GetArrayItem(l11, 0)->valuedouble, 30000.0 * 4.0, 1e-12);
    }
    for (int i = 0; i < TF4_N; i++) {
        double kxx = tf4_mat(b, "k", i, 0, 0), kyy = tf4_mat(b, "k", i, 1, 1);
        double cxx = tf4_mat(b, "c", i, 0, 0), cyy = tf4_mat(b, "c", i, 1, 1);
        /* Fig 4 b: stiffness rising with speed, the loaded direction stiffer */
        T_CHECK(kxx > 0 && kyy > 0 && kxx >= kyy * (1 - 1e-3));
        if (i > 0) {
            T_CHECK(kxx > tf4_mat(b, "k", i - 1, 0, 0));
            T_CHECK(kyy > tf4_mat(b, "k", i - 1, 1, 1));
            /* Fig 4 c: damping rising with the load */
            T_CHECK(cxx > tf4_mat(b, "c", i - 1, 0, 0));
            T_CHECK(tf4_at(b, "eccentricity_ratio", i) > tf4_at(b, "eccentricity_ratio", i - 1));
        }
        /* symmetric K and C, and no cross-coupling (symmetric about the load line) */
        T_CHECK(fabs(tf4_mat(b, "k", i, 0, 1) - tf4_mat(b, "k", i, 1, 0)) <= 1e-6 * kxx);
        T_CHECK(fabs(tf4_mat(b, "k", i, 0, 1)) <= 1e-6 * kxx);
        T_CHECK(fabs(tf4_mat(b, "c", i, 0, 1)) <= 1e-6 * cxx);
        T_CHECK(fabs(tf4_at(b, "attitude_deg", i)) <= 1e-6);
        T_CHECK(cxx > 0 && cyy > 0);
        /* Fig 4 d: a fitted added mass, of the sign of a stiffness that grows with the
         * excitation frequency (negative), shrinking in size as 1 / Omega */
        T_CHECK(tf4_mat(b, "m", i, 0, 0) < 0 && tf4_mat(b, "m", i, 1, 1) < 0);
        if (i > 0)
            T_CHECK(fabs(tf4_mat(b, "m", i, 0, 0)) < fabs(tf4_mat(b, "m", i - 1, 0, 0)));
    }
    /* light load: K ∝ Omega, C constant, M ∝ 1/Omega between 25 and 50 rpm (eps 0.03 -> 0.06) */
    T_CHECK_REL(tf4_mat(b, "k", 1, 1, 1) / tf4_mat(b, "k", 0, 1, 1), 2.0, 0.03);
    T_CHECK_REL(tf4_mat(b, "c", 1, 1, 1) / tf4_mat(b, "c", 0, 1, 1), 1.0, 0.03);
    T_CHECK_REL(tf4_mat(b, "m", 0, 1, 1) / tf4_mat(b, "m", 1, 1, 1), 2.0, 0.03);
    /* load ∝ Omega^2: K grows faster than Omega (75 -> 150 rpm, 150 -> 300 rpm) */
    T_CHECK(tf4_mat(b, "k", 5, 0, 0) / tf4_mat(b, "k", 2, 0, 0) > 2.05);
    T_CHECK(tf4_mat(b, "k", 11, 0, 0) / tf4_mat(b, "k", 5, 0, 0) > 2.3);

    /* similarity: 2 eta at 75 rpm under the same 30 kN is the 150 rpm state of the example */
    {
        char *u2 = tf4_variant(unit, 2 * 0.028, 75.0);
        char *o2 = u2 ? tf4_run(u2, "{\"type\":\"bearing_coefficients\",\"bearing\":\"" TF4_NAME
                                    "\",\"frequency_dependent\":true,\"speed_rpm\":75}")
                      : NULL;
        cJSON *d2 = o2 ? cJSON_Parse(o2) : NULL;
        const cJSON *b2 = tf4_bearing(d2);
        T_CHECK(b2 != NULL);
        if (b2) {
            T_CHECK_REL(tf4_at(b2, "eccentricity_ratio", 0), tf4_at(b, "eccentricity_ratio", 5),
                        1e-6);
            for (int r = 0; r < 2; r++) {
                T_CHECK_REL(tf4_mat(b2, "k", 0, r, r), tf4_mat(b, "k", 5, r, r), 1e-6);
                T_CHECK_REL(tf4_mat(b2, "c", 0, r, r), 2 * tf4_mat(b, "c", 5, r, r), 1e-6);
                T_CHECK_REL(tf4_mat(b2, "m", 0, r, r), 4 * tf4_mat(b, "m", 5, r, r), 1e-5);
            }
        }
        cJSON_Delete(d2);
        free(u2);
        api_free(o2);
    }
done:
    cJSON_Delete(doc);
    api_free(out);
    free(unit);
}

/* The fitted M at 150 rpm is the least-squares slope of Re Z(w) against -w^2 over
 * 0.5 ... 1.5 Omega (T Fig 4 d), recomputed here from the impedance of the pad assembly. */
T_TEST(tfig4_added_mass_is_the_impedance_fit)
{
    core_tilt_geom g = {1.1, 0.3, 2.5e-4, 0.028, 12, 26 * TF4_PI / 180, 0.6, 0.0, 15 * TF4_PI / 180,
                        0.0, 0};
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    T_CHECK(ws != NULL);
    if (!ws)
        return;
    double om = 150 * TF4_PI / 30, load[2] = {30000, 0};
    core_bearing_result r;
    memset(&r, 0, sizeof r);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    /* Re Z = K - w^2 M: ordinary least squares in the regressor s = -w^2 */
    double sx = 0, sxx = 0, sy = 0, sxy = 0;
    const double f[5] = {0.5, 0.75, 1.0, 1.25, 1.5};
    for (int i = 0; i < 5; i++) {
        double complex z[2][2];
        T_CHECK_EQ(core_bearing_tilt_impedance(ws, f[i] * om, z, NULL), CORE_OK);
        double s = -(f[i] * om) * (f[i] * om), y = creal(z[0][0]);
        sx += s;
        sxx += s * s;
        sy += y;
        sxy += s * y;
    }
    double m_fit = (5 * sxy - sx * sy) / (5 * sxx - sx * sx);
    core_bearing_tilt_ws_destroy(ws);

    size_t len = 0;
    char *unit = t_read_data(TF4_UNIT, &len);
    char *out = unit ? tf4_run(unit, "{\"type\":\"bearing_coefficients\",\"bearing\":\"" TF4_NAME
                                     "\",\"frequency_dependent\":true,\"speed_rpm\":150}")
                     : NULL;
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *b = tf4_bearing(doc);
    T_CHECK_REL(tf4_mat(b, "m", 0, 0, 0), m_fit, 1e-6);
    cJSON_Delete(doc);
    api_free(out);
    free(unit);
}

/* "bearing-layout" (T Fig 4 a): 12 pads, 12 pivots, the load arrow; refused without geometry. */
T_TEST(tfig4_layout_plot)
{
    size_t len = 0;
    char *unit = t_read_data(TF4_UNIT, &len);
    char *out = unit ? tf4_run(unit, "{\"type\":\"bearing_coefficients\",\"bearing\":\"" TF4_NAME
                                     "\",\"speed_rpm\":{\"from\":75,\"to\":150,\"steps\":2}}")
                     : NULL;
    T_CHECK(out != NULL);
    if (!out) {
        free(unit);
        return;
    }
    char *svg = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("bearing_coefficients", out, strlen(out), unit, len, "bearing-layout",
                            0, &svg, &err),
               CORE_OK);
    T_CHECK(svg && t_svg_well_formed(svg));
    /* 12 pads (their fill), the journal and two arrowheads are polygons; pivots and the
     * journal centre are circles */
    T_CHECK_EQ(svg ? t_count(svg, "fill=\"#9ecae1\"") : 0, 12);
    T_CHECK_EQ(svg ? t_count(svg, "<polygon") : 0, 15);
    T_CHECK(svg && t_count(svg, "<circle") >= 13);
    T_CHECK(svg && strstr(svg, "12 tilting pads") && strstr(svg, "load 30 kN") &&
            strstr(svg, "bearing-layout"));
    api_free(svg);
    svg = NULL;
    int found = 0;
    for (const char *const *n = api_plot_names("bearing_coefficients"); n && *n; n++)
        found |= strcmp(*n, "bearing-layout") == 0;
    T_CHECK(found);

    /* a plain bearing: the bush, no pivots (the turbine guide of the 45 MW example) */
    {
        size_t l2 = 0;
        char *k45 = t_read_data("../../examples/kaplan_45mw_computed_bearings.json", &l2);
        char *o2 = k45 ? tf4_run(k45, "{\"type\":\"bearing_coefficients\",\"bearing\":"
                                      "\"turbine guide\",\"speed_rpm\":{\"from\":100,\"to\":"
                                      "125,\"steps\":2}}")
                       : NULL;
        T_CHECK(o2 != NULL);
        if (o2) {
            T_CHECK_EQ(api_plot_svg("bearing_coefficients", o2, strlen(o2), k45, l2,
                                    "bearing-layout", 1, &svg, &err),
                       CORE_OK);
            T_CHECK(svg && t_svg_well_formed(svg) && strstr(svg, "plain bush"));
            T_CHECK_EQ(svg ? t_count(svg, "fill=\"#9ecae1\"") : 0, 1);
            T_CHECK_EQ(svg ? t_count(svg, "fill=\"#d62728\"/>") : 0, 1); /* no pivots */
            api_free(svg);
            svg = NULL;
        }
        api_free(o2);
        free(k45);
    }

    /* a result without the bearing's geometry member */
    cJSON *doc = cJSON_Parse(out);
    cJSON_DeleteItemFromObjectCaseSensitive(tf4_bearing(doc) ? (cJSON *)tf4_bearing(doc) : doc,
                                            "geometry");
    char *bad = cJSON_PrintUnformatted(doc);
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("bearing_coefficients", bad, strlen(bad), unit, len, "bearing-layout",
                            0, &svg, &err),
               CORE_E_INVALID);
    T_CHECK(svg == NULL);
    cJSON_free(bad);
    /* no bearings at all */
    const char empty[] = "{\"speed_rpm\":[75],\"bearings\":[]}";
    T_CHECK_EQ(api_plot_svg("bearing_coefficients", empty, strlen(empty), unit, len,
                            "bearing-layout", 0, &svg, &err),
               CORE_E_INVALID);
    cJSON_Delete(doc);
    api_free(out);
    free(unit);
}
