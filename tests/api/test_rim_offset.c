/* tests/api/test_rim_offset.c — the rim offset's sign made hard to miss (issue 16 item 4):
 * the unit's warnings[] say which way the rim sits (api/plausible.c), and the sign convention
 * (rim centre below the hub positive, paper B's) reproduces both papers' trends:
 *   B (txt lines 2955-2960): with the rim displaced to B's l/h = -0.2, -0.4 the lower natural
 *     frequency falls and the upper rises; the opposite direction does the opposite;
 *   D (txt lines 3915-3918, Fig 10): at alpha = 0.7 a rim lifted by l/h = 0.2 (D's sign,
 *     i.e. rim_offset = -0.6 m here) makes the rotor response much larger than with l = 0
 *     (D: underestimated by 72 % when omitted); typing D's +0.2 as +0.6 m makes it smaller.
 * The units are examples/generator_70mw.json's (B) and _d_5pct's (D) data, written inline
 * at alpha = 0.7; frequencies and displacements come from modal and static jobs. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plausible.h"
#include "api/unit.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

/* The 70 MW rotor (B, D Table 1) at alpha = 0.7: massless EB shaft 4.55 + 1.95 m, rotor at
 * the hub, k1 = k2 = 7e8 N/m, rim h = 3 m with offset l; pull model / ke / stator
 * eccentricity as given. No damping (B's undamped frequencies). */
static void rotor(char *buf, size_t n, double l, const char *model, double ke, double ecc)
{
    snprintf(buf, n,
             "{\"materials\": {\"m\": {\"E\": 2e11, \"nu\": 0.3, \"rho\": 0}},"
             " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": ["
             "  {\"length\": 4.55, \"outer_diameter\": 0.799938, \"material\": \"m\"},"
             "  {\"length\": 1.95, \"outer_diameter\": 0.799938, \"material\": \"m\"}]},"
             " \"rigid_bodies\": [{\"z\": 4.55, \"mass\": 336000, \"Jp\": 5.3e6, \"Jt\": 3.3e6}],"
             " \"bearings\": [{\"z\": 0, \"k\": [[7e8, 0], [0, 7e8]]},"
             "   {\"z\": 6.5, \"k\": [[7e8, 0], [0, 7e8]]}],"
             " \"generator\": {\"hub_z\": 4.55, \"rim_height\": 3, \"rim_offset\": %.17g,"
             "   \"air_gap\": 0.022, \"magnetic_pull\": {\"model\": \"%s\", \"k_radial\": %.17g},"
             "   \"stator_eccentricity\": {\"x\": %.17g, \"y\": 0}}}",
             l, model, ke, ecc);
}

/* The message of the unit's warning at /generator/rim_offset ("" when none), and the number
 * of warnings in *n (api_plausible_warnings_text: what POST/PUT /units and validate report). */
static const char *warning_of(const char *unit_json, int *n)
{
    static char text[512];
    char *arr = NULL;
    text[0] = '\0';
    *n = 0;
    T_CHECK_EQ(api_plausible_warnings_text(unit_json, strlen(unit_json), NULL, 0, &arr), CORE_OK);
    cJSON *a = arr ? cJSON_Parse(arr) : NULL;
    const cJSON *w;
    cJSON_ArrayForEach(w, a)
    {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(w, "pointer");
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(w, "message");
        (*n)++;
        if (cJSON_IsString(p) && strcmp(p->valuestring, "/generator/rim_offset") == 0 &&
            cJSON_IsString(m))
            snprintf(text, sizeof text, "%s", m->valuestring);
    }
    cJSON_Delete(a);
    api_free(arr);
    return text;
}

T_TEST(rimoff_warnings_say_which_way)
{
    char unit[2048];
    int n = 0;
    rotor(unit, sizeof unit, 0.6, "linear", 3.31e8, 0);
    T_CHECK(strstr(warning_of(unit, &n), "rim centre 0.6 m below the hub") != NULL);
    T_CHECK_EQ(n, 1);
    rotor(unit, sizeof unit, -1.2, "linear", 3.31e8, 0);
    const char *w = warning_of(unit, &n);
    T_CHECK(strstr(w, "rim centre 1.2 m above the hub (the rim spans the hub level)") != NULL);
    T_CHECK(strstr(w, "typed negative") != NULL);
    rotor(unit, sizeof unit, -1.8, "linear", 3.31e8, 0);
    T_CHECK(strstr(warning_of(unit, &n), "(the whole rim lies above it)") != NULL);
    /* no offset, no warning */
    rotor(unit, sizeof unit, 0.0, "linear", 3.31e8, 0);
    T_CHECK_STR(warning_of(unit, &n), "");
    T_CHECK_EQ(n, 0);
}

/* Lowest and highest undamped frequency at 0 rpm (Hz). */
static void freqs(double l, double *lo, double *hi)
{
    char unit[2048];
    rotor(unit, sizeof unit, l, "linear", 3.31e8, 0);
    char *out =
        t_job_run(unit, "{\"type\": \"modal\", \"speed_rpm\": 0, \"modes\": 4}", 1, 0, NULL);
    cJSON *o = out ? cJSON_Parse(out) : NULL;
    const cJSON *md = cJSON_GetObjectItemCaseSensitive(o, "modes");
    int n = cJSON_GetArraySize(md);
    *lo = *hi = NAN;
    if (n == 4) {
        *lo = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(md, 0), "freq_hz")->valuedouble;
        *hi = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(md, 3), "freq_hz")->valuedouble;
    }
    cJSON_Delete(o);
    api_free(out);
}

T_TEST(rimoff_paper_b_trend)
{
    double lo0, hi0, lo2, hi2, lo4, hi4, lop, hip;
    freqs(0.0, &lo0, &hi0);
    freqs(-0.6, &lo2, &hi2); /* B's l/h = -0.2 */
    freqs(-1.2, &lo4, &hi4); /* B's l/h = -0.4 */
    freqs(0.6, &lop, &hip);  /* the opposite direction */
    T_CHECK(lo4 < lo2 && lo2 < lo0 && hi0 < hi2 && hi2 < hi4);
    T_CHECK(lop > lo0 && hip < hi0);
    /* alpha = 0.7, l = 0: the closed form of examples/README.md (3.572 / 6.076 Hz) */
    T_CHECK_REL(lo0, 3.572, 2e-4);
    T_CHECK_REL(hi0, 6.076, 2e-4);
    printf("note B alpha 0.7: lower %.4f / %.4f / %.4f Hz (l/h 0, -0.2, -0.4), +0.2: %.4f\n", lo0,
           lo2, lo4, lop);
}

/* Rotor displacement |q_hub| / dR of the static solution (D's e'). */
static double response(double l, double u0)
{
    char unit[2048];
    rotor(unit, sizeof unit, l, "nonlinear", 3.293e8, u0 * 0.022);
    char *out =
        t_job_run(unit, "{\"type\": \"static\", \"speed_rpm\": 125, \"modes\": 4}", 1, 0, NULL);
    cJSON *o = out ? cJSON_Parse(out) : NULL;
    const cJSON *d = cJSON_GetObjectItemCaseSensitive(o, "rotor_displacement");
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(d, "hub");
    double v = cJSON_IsNumber(h) && cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, "found"))
                   ? h->valuedouble
                   : NAN;
    cJSON_Delete(o);
    api_free(out);
    return v;
}

T_TEST(rimoff_paper_d_sign)
{
    /* D prints no u0 for its 72 %; ours is +55 % at small u0 rising to +79 % at 4 % and
     * passes 72 % near 3.6 % (docs/rim_offset.md); the wrong sign gives -18 ... -20 %. */
    double u0 = 0.036, e0 = response(0.0, u0), eD = response(-0.6, u0), eW = response(0.6, u0);
    T_CHECK(eD / e0 - 1 > 0.65 && eD / e0 - 1 < 0.80);
    T_CHECK(eW / e0 - 1 < -0.15 && eW / e0 - 1 > -0.25);
    printf("note D alpha 0.7 u0 %.3f: e' %.5f (l = 0), %+.1f %% typed -0.6 m, %+.1f %% typed "
           "+0.6 m\n",
           u0, e0, 100 * (eD / e0 - 1), 100 * (eW / e0 - 1));
}
