/* tests/api/test_bearing_static_load.c — "load": {"from": "static"} on a geometry bearing
 * (api/bearing_geom.c, api/job_bearing.c, core/bearing_load.h).
 *
 * Independent references: statics. With two bearings the reactions to the runner's lateral
 * force F at z_t are the lever rule F (z_t - z1) / (z2 - z1) and F - that, whatever the films
 * do; with three (examples/kaplan_45mw_static_loads.json, paper F's 55 kN on the runner) the
 * loads must still balance F and its moment about the top. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/unit.h"
#include "core/bearing_geom.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define SL_MAT "\"materials\":{\"steel\":{\"E\":2.06e11,\"nu\":0.3,\"rho\":7850}}"
#define SL_SHAFT                                                                                   \
    "\"shaft\":{\"sections\":[{\"length\":6.3,\"outer_diameter\":0.71,\"material\":\"steel\","     \
    "\"elements\":9}]}"
#define SL_TILT                                                                                    \
    "\"type\":\"tilting_pad\",\"diameter\":0.93,\"length\":0.27,\"radial_clearance\":3.15e-4,"     \
    "\"pads\":8,\"pad_arc_deg\":38,\"pivot_offset\":0.6,\"preload\":0.27,\"first_pivot_deg\":22."  \
    "5,"                                                                                           \
    "\"viscosity\":0.0283"
#define SL_SHORT                                                                                   \
    "\"type\":\"plain\",\"model\":\"short\",\"diameter\":0.82,\"length\":0.31,"                    \
    "\"radial_clearance\":3.9e-4,\"viscosity\":0.0291"
#define SL_FROM "\"load\":{\"from\":\"static\"}"
#define SL_TURB(fx, fy)                                                                            \
    "\"turbine\":{\"z\":5.9,\"radius\":1.9,\"clearance\":0.001,\"contact_stiffness\":1e11,"        \
    "\"lateral_force\":{\"x\":" fx ",\"y\":" fy "}}"
/* two guide bearings at z = 0.45 m and 4.35 m */
#define SL_UNIT(g0, g1, turb)                                                                      \
    "{\"name\":\"static loads\",\"rated_speed_rpm\":125," SL_MAT "," SL_SHAFT                      \
    ",\"bearings\":[{\"name\":\"upper\",\"z\":0.45,\"geometry\":{" g0 "}},{\"name\":\"lower\","    \
    "\"z\":4.35,\"geometry\":{" g1 "}}]," turb "}"
#define SL_OK SL_UNIT(SL_TILT "," SL_FROM, SL_SHORT "," SL_FROM, SL_TURB("41700", "-12300"))

static void sl_err(const char *text, const char *ptr, const char *substr, int line)
{
    api_report rep;
    api_unit *u = NULL;
    core_code rc = api_unit_parse(text, strlen(text), &u, &rep);
    int hit = 0;
    for (size_t i = 0; i < rep.n; i++)
        hit |= strcmp(rep.errors[i].where, ptr) == 0 && strstr(rep.errors[i].detail, substr);
    if (rc != API_E_SCHEMA || u || !hit)
        t_fail(__FILE__, line, "sl_err", "want %s '%s'; got rc %d, %zu errors, first %s '%s'", ptr,
               substr, (int)rc, rep.n, rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    api_unit_destroy(u);
}

#define SL_ERR(load1, ptr, substr)                                                                 \
    sl_err(SL_UNIT(SL_TILT "," SL_FROM, SL_SHORT ",\"load\":" load1, SL_TURB("41700", "0")), ptr,  \
           substr, __LINE__)

T_TEST(staticload_parse_and_refusals)
{
    api_report rep;
    api_unit *u = NULL;
    const char *ok = SL_UNIT(SL_TILT ",\"load\":{\"from\":\"static\",\"min_force\":1250}",
                             SL_SHORT "," SL_FROM, SL_TURB("41700", "-12300"));
    T_CHECK_EQ(api_unit_parse(ok, strlen(ok), &u, &rep), CORE_OK);
    const core_unit *cu = u ? api_unit_core(u) : NULL;
    if (cu) {
        const core_bearing_geom *g0 = cu->bearings[0].geometry, *g1 = cu->bearings[1].geometry;
        T_CHECK(g0 && g1 && g0->load_from_static && g1->load_from_static);
        if (g0 && g1) {
            T_CHECK_REL(g0->load_min_force, 1250, 0);
            T_CHECK(g1->load_min_force < 0); /* the default rule */
            T_CHECK_EQ(g1->load_force, 0);
        }
    }
    api_unit_destroy(u);
    const char *lp = "/bearings/1/geometry/load/";
    char p[64];
    strcpy(p, lp);
    strcat(p, "force");
    SL_ERR("{\"from\":\"static\",\"force\":1000,\"direction_deg\":0}", p, "not allowed");
    strcpy(p, lp);
    strcat(p, "direction_deg");
    SL_ERR("{\"from\":\"static\",\"direction_deg\":0}", p, "not allowed");
    strcpy(p, lp);
    strcat(p, "from");
    SL_ERR("{\"from\":\"dynamic\"}", p, "must be 'static'");
    SL_ERR("{\"from\":7}", p, "");
    strcpy(p, lp);
    strcat(p, "min_force");
    SL_ERR("{\"from\":\"static\",\"min_force\":-3}", p, "");
    SL_ERR("{\"from\":\"static\",\"min_force\":0}", p, "short model");
    SL_ERR("{\"force\":1000,\"direction_deg\":0,\"min_force\":10}", p, "only allowed with");
    strcpy(p, lp);
    strcat(p, "colour");
    SL_ERR("{\"from\":\"static\",\"colour\":1}", p, "unknown member");
}

/* The bearing_coefficients member's load of bearing b at speed row r. */
static int sl_load(const cJSON *arr, int b, int r, double xy[2])
{
    const cJSON *o = cJSON_GetArrayItem(arr, b);
    const cJSON *ld = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, "load"), r);
    const cJSON *x = cJSON_GetArrayItem(ld, 0), *y = cJSON_GetArrayItem(ld, 1);
    if (!cJSON_IsNumber(x) || !cJSON_IsNumber(y))
        return 0;
    xy[0] = x->valuedouble;
    xy[1] = y->valuedouble;
    return 1;
}

T_TEST(staticload_modal_lever_rule)
{
    char *out =
        t_job_run(SL_OK, "{\"type\":\"modal\",\"speed_rpm\":117.5,\"modes\":4}", 1, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    const cJSON *bc = cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients");
    double l0[2] = {0, 0}, l1[2] = {0, 0};
    T_CHECK(sl_load(bc, 0, 0, l0) && sl_load(bc, 1, 0, l1));
    /* statics: lever rule about the upper bearing, runner at 5.9 m */
    double s1 = (5.9 - 0.45) / (4.35 - 0.45), s0 = 1 - s1;
    T_CHECK_REL(l1[0], s1 * 41700, 1e-9);
    T_CHECK_REL(l1[1], s1 * -12300, 1e-9);
    T_CHECK_REL(l0[0], s0 * 41700, 1e-9);
    T_CHECK_REL(l0[1], s0 * -12300, 1e-9);
    cJSON_Delete(doc);
    free(out);
}

T_TEST(staticload_example_campbell_balances)
{
    size_t len = 0;
    char *unit = t_read_data("../../examples/kaplan_45mw_static_loads.json", &len);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    char *out =
        t_job_run(unit,
                  "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":250,\"steps\":11},"
                  "\"modes\":6,\"orders\":[1]}",
                  2, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    const cJSON *bc = cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients");
    T_CHECK_EQ(cJSON_GetArraySize(bc), 3);
    const cJSON *lf = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(bc, 1), "load_from");
    T_CHECK(cJSON_IsString(lf) && strcmp(lf->valuestring, "static") == 0);
    /* example: bearings at z = 0, 3.5, 9.0 m; 55 kN along +x on the runner at 10.5 m */
    const double z[3] = {0.0, 3.5, 9.0}, f = 55000, zt = 10.5;
    for (int r = 0; r < 11; r++) {
        double fx = 0, fy = 0, mx = 0, my = 0, l[2];
        for (int b = 0; b < 3; b++) {
            T_CHECK(sl_load(bc, b, r, l));
            fx += l[0];
            fy += l[1];
            mx += z[b] * l[0];
            my += z[b] * l[1];
        }
        T_CHECK_ABS(fx - f, 0, 1e-7 * f);
        T_CHECK_ABS(fy, 0, 1e-7 * f);
        T_CHECK_ABS(mx - zt * f, 0, 1e-7 * zt * f);
        T_CHECK_ABS(my, 0, 1e-7 * zt * f);
    }
    /* the turbine guide carries most of it, the same way as the runner force */
    double lt[2] = {0, 0};
    T_CHECK(sl_load(bc, 2, 10, lt));
    T_CHECK(lt[0] > f);
    /* 0 rpm is below min_speed_rpm (5 % of 125 rpm): listed as clamped */
    const cJSON *cl =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(bc, 0), "clamped_speeds_rpm");
    T_CHECK_EQ(cJSON_GetArraySize(cl), 1);
    const cJSON *modes = cJSON_GetObjectItemCaseSensitive(doc, "modes");
    T_CHECK(cJSON_GetArraySize(modes) == 6);
    /* bearing_coefficients of one bearing: the coupled loads, the same at the same speed */
    char *o2 = t_job_run(unit,
                         "{\"type\":\"bearing_coefficients\",\"bearing\":\"turbine guide\","
                         "\"speed_rpm\":{\"from\":225,\"to\":250,\"steps\":2}}",
                         1, 0, NULL);
    cJSON *d2 = o2 ? cJSON_Parse(o2) : NULL;
    const cJSON *b2 = cJSON_GetObjectItemCaseSensitive(d2, "bearings");
    double l2[2] = {0, 0};
    T_CHECK_EQ(cJSON_GetArraySize(b2), 1);
    T_CHECK(sl_load(b2, 0, 1, l2));
    T_CHECK_ABS(l2[0] - lt[0], 0, 1e-7 * f);
    T_CHECK_ABS(l2[1] - lt[1], 0, 1e-7 * f);
    /* frequency-dependent: the same loads (the iteration is synchronous), tilting pads refitted
     * with an added mass at those loads */
    char *o3 =
        t_job_run(unit,
                  "{\"type\":\"bearing_coefficients\",\"speed_rpm\":{\"from\":225,\"to\":250,"
                  "\"steps\":2},\"frequency_dependent\":true}",
                  1, 0, NULL);
    cJSON *d3 = o3 ? cJSON_Parse(o3) : NULL;
    const cJSON *b3 = cJSON_GetObjectItemCaseSensitive(d3, "bearings");
    double l3[2] = {0, 0};
    T_CHECK_EQ(cJSON_GetArraySize(b3), 3);
    T_CHECK(sl_load(b3, 2, 1, l3));
    T_CHECK_ABS(l3[0] - lt[0], 0, 1e-7 * f);
    const cJSON *m0 = cJSON_GetArrayItem(
        cJSON_GetArrayItem(
            cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(b3, 1), "m"), 1),
            0),
        0);
    T_CHECK(cJSON_IsNumber(m0) && m0->valuedouble != 0);
    cJSON_Delete(d3);
    free(o3);
    cJSON_Delete(d2);
    free(o2);
    cJSON_Delete(doc);
    free(out);
    free(unit);
}

T_TEST(staticload_refused_without_load)
{
    /* nothing loads the rotor and the short model has no min_force: no film equilibrium */
    t_job_refused(SL_UNIT(SL_TILT "," SL_FROM, SL_SHORT "," SL_FROM, SL_TURB("0", "0")),
                  "{\"type\":\"modal\",\"speed_rpm\":100}", "/bearings/1/geometry",
                  "load from the static solution");
    /* with one it runs; the tilting pads at zero load are fine */
    char *out = t_job_run(SL_UNIT(SL_TILT "," SL_FROM,
                                  SL_SHORT ",\"load\":{\"from\":\"static\",\"min_force\":875}",
                                  SL_TURB("0", "0")),
                          "{\"type\":\"modal\",\"speed_rpm\":100,\"modes\":2}", 1, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    double l[2] = {0, 0};
    T_CHECK(sl_load(cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients"), 1, 0, l));
    T_CHECK_REL(l[0], 875, 0);
    cJSON_Delete(doc);
    free(out);
}
