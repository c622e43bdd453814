/* tests/api/test_bearing_source.c — typed coefficients beside a geometry and a request's
 * "bearings": "computed" | "typed" switch (issue 6, api/job_bearing.c, api/unit_components.c).
 *
 * References: examples/kaplan_45mw.json holds paper F's typed k, c; the same values stand
 * beside the geometries of examples/kaplan_45mw_computed_bearings.json, so a "typed" run of
 * the latter is the same FE model as the former (identical frequencies, independent of our
 * bearing solver), and a "computed" run is not. The rigid-rotor unit is that of
 * tests/api/test_bearing_job.c (Friswell et al. 2010 Ex. 5.5.1, Ocvirk short bearing). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/bearing_int.h"
#include "api/job.h"
#include "api/unit.h"
#include "core/fe.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define BS_MAT "\"materials\":{\"air\":{\"E\":2.1e11,\"nu\":0.3,\"rho\":0}}"
#define BS_SHAFT                                                                                   \
    "\"shaft\":{\"sections\":[{\"length\":0.4,\"outer_diameter\":0.12,\"material\":\"air\"}]}"
#define BS_DISK "\"rigid_bodies\":[{\"name\":\"disk\",\"z\":0,\"mass\":48750,\"Jt\":2350,\"Jp\":0}]"
#define BS_SHORT                                                                                   \
    "\"geometry\":{\"type\":\"plain\",\"model\":\"short\",\"diameter\":0.1,\"length\":0.03,"       \
    "\"radial_clearance\":1e-4,\"viscosity\":0.1,\"load\":{\"force\":525,\"direction_deg\":-90}}"
#define BS_K "\"k\":[[3.715e7,1.23e6],[-2.61e6,2.945e7]]"
#define BS_C "\"c\":[[1.385e5,2.1e3],[2.1e3,9.65e4]]"
#define BS_TAB                                                                                     \
    "\"speed_table\":[{\"speed_rpm\":500,\"k\":[[2.385e7,0],[0,1.9e7]],\"c\":[[1.1e5,0],[0,"       \
    "9e4]]},{\"speed_rpm\":2500,\"k\":[[4.1e7,3e6],[-3e6,3.6e7]],\"c\":[[1.5e5,0],[0,1.2e5]]}]"
#define BS_UNIT(brg)                                                                               \
    "{\"name\":\"rigid rotor\",\"rated_speed_rpm\":1500," BS_MAT "," BS_SHAFT "," BS_DISK          \
    ",\"bearings\":[{\"name\":\"guide\",\"z\":0," brg "}]}"

/* Create, run every chunk, finish. Returns the result (api_free) or NULL. */
static char *bs_run(const char *unit, const char *req)
{
    return t_job_run(unit, req, 2, 0, NULL);
}

/* Every number of member key in every element of array arr of a and b: equal to rtol
 * (want_equal) or, over all of them, at least one differs by more than rtol. */
static void bs_compare(
    const cJSON *a, const cJSON *b, const char *arr, const char *key, double rtol, int want_equal)
{
    const cJSON *ma = cJSON_GetObjectItemCaseSensitive(a, arr);
    const cJSON *mb = cJSON_GetObjectItemCaseSensitive(b, arr);
    T_CHECK(cJSON_GetArraySize(ma) > 0);
    T_CHECK_EQ(cJSON_GetArraySize(ma), cJSON_GetArraySize(mb));
    double worst = 0;
    size_t n = 0;
    for (int t = 0; t < cJSON_GetArraySize(ma); t++) {
        const cJSON *fa = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(ma, t), key);
        const cJSON *fb = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(mb, t), key);
        T_CHECK_EQ(cJSON_GetArraySize(fa), cJSON_GetArraySize(fb));
        for (int i = 0; i < cJSON_GetArraySize(fa); i++) {
            const cJSON *x = cJSON_GetArrayItem(fa, i), *y = cJSON_GetArrayItem(fb, i);
            if (!cJSON_IsNumber(x) || !cJSON_IsNumber(y))
                continue;
            double d = fabs(x->valuedouble - y->valuedouble) / fmax(fabs(y->valuedouble), 1e-300);
            if (want_equal)
                T_CHECK_REL(x->valuedouble, y->valuedouble, rtol);
            worst = fmax(worst, d);
            n++;
        }
    }
    T_CHECK(n > 0);
    if (!want_equal)
        T_CHECK(worst > rtol);
}

/* Campbell of the 45 MW unit: "typed" on the computed-bearings example = the typed example
 * (1e-12 relative), "computed" differs; typed results carry no bearing_coefficients. */
T_TEST(bearingsource_campbell_typed_equals_paper_f)
{
    size_t lt = 0, lc = 0;
    char *typed = t_read_data("../../examples/kaplan_45mw.json", &lt);
    char *comp = t_read_data("../../examples/kaplan_45mw_computed_bearings.json", &lc);
    T_CHECK(typed && comp);
    if (!typed || !comp) {
        free(typed);
        free(comp);
        return;
    }
#define BS_CAMPB                                                                                   \
    "\"type\":\"campbell\",\"speed_rpm\":{\"from\":60,\"to\":185,\"steps\":6},\"modes\":6"
    char *o_ref = bs_run(typed, "{" BS_CAMPB "}");
    char *o_typ = bs_run(comp, "{" BS_CAMPB ",\"bearings\":\"typed\"}");
    char *o_cmp = bs_run(comp, "{" BS_CAMPB ",\"bearings\":\"computed\"}");
    char *o_def = bs_run(comp, "{" BS_CAMPB "}");
    cJSON *ref = o_ref ? cJSON_Parse(o_ref) : NULL, *typ = o_typ ? cJSON_Parse(o_typ) : NULL;
    cJSON *cmp = o_cmp ? cJSON_Parse(o_cmp) : NULL, *def = o_def ? cJSON_Parse(o_def) : NULL;
    T_CHECK(ref && typ && cmp && def);
    if (ref && typ && cmp && def) {
        bs_compare(typ, ref, "modes", "freq_hz", 1e-12, 1);
        bs_compare(typ, ref, "modes", "damping_ratio", 1e-12, 1);
        bs_compare(cmp, ref, "modes", "freq_hz", 1e-6, 0);
        bs_compare(def, cmp, "modes", "freq_hz", 0, 1); /* computed is the default */
        T_CHECK(!cJSON_GetObjectItemCaseSensitive(typ, "bearing_coefficients"));
        const cJSON *bc = cJSON_GetObjectItemCaseSensitive(cmp, "bearing_coefficients");
        T_CHECK_EQ(cJSON_GetArraySize(bc), 3);
        /* 6 speeds: tables of at most 8 rows are solved at every speed */
        for (int b = 0; b < cJSON_GetArraySize(bc); b++)
            T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(
                           cJSON_GetArrayItem(bc, b), "solved_speeds_rpm")),
                       6);
    }
#undef BS_CAMPB
    cJSON_Delete(ref);
    cJSON_Delete(typ);
    cJSON_Delete(cmp);
    cJSON_Delete(def);
    api_free(o_ref);
    api_free(o_typ);
    api_free(o_cmp);
    api_free(o_def);
    free(typed);
    free(comp);
}

/* Typed k / c / speed_table beside a geometry parse (and are validated as without it). */
T_TEST(bearingsource_unit_geometry_and_typed)
{
    static const char with_k[] = BS_UNIT(BS_K "," BS_C "," BS_SHORT);
    api_report rep;
    api_unit *u = NULL;
    T_CHECK_EQ(api_unit_parse(with_k, strlen(with_k), &u, &rep), CORE_OK);
    const core_unit *cu = api_unit_core(u);
    T_CHECK(cu && cu->bearings[0].geometry != NULL);
    if (cu) {
        T_CHECK_REL(cu->bearings[0].coef.k[0][0], 3.715e7, 0);
        T_CHECK_REL(cu->bearings[0].coef.k[1][0], -2.61e6, 0);
        T_CHECK_REL(cu->bearings[0].coef.c[1][1], 9.65e4, 0);
        T_CHECK_EQ(cu->bearings[0].n_table, 0);
    }
    T_CHECK_EQ(api_unit_bearing_typed(u, 0), 1);
    T_CHECK_EQ(api_unit_bearing_typed(u, 1), 0);
    T_CHECK_EQ(api_unit_bearing_typed(NULL, 0), 0);
    api_unit_destroy(u);

    static const char with_tab[] = BS_UNIT(BS_TAB "," BS_SHORT);
    u = NULL;
    T_CHECK_EQ(api_unit_parse(with_tab, strlen(with_tab), &u, &rep), CORE_OK);
    cu = api_unit_core(u);
    T_CHECK(cu && cu->bearings[0].geometry && cu->bearings[0].n_table == 2);
    T_CHECK_EQ(api_unit_bearing_typed(u, 0), 1);
    api_unit_destroy(u);

    static const char geom_only[] = BS_UNIT(BS_SHORT);
    u = NULL;
    T_CHECK_EQ(api_unit_parse(geom_only, strlen(geom_only), &u, &rep), CORE_OK);
    T_CHECK_EQ(api_unit_bearing_typed(u, 0), 0);
    api_unit_destroy(u);

    /* errors: as for a bearing without geometry, and c / m need k */
    static const struct {
        const char *unit, *ptr, *substr;
    } bad[] = {
        {BS_UNIT(BS_K "," BS_TAB "," BS_SHORT), "/bearings/0/speed_table", "not both"},
        {BS_UNIT("\"k\":[[1e7,0]]," BS_SHORT), "/bearings/0/k", ""},
        {BS_UNIT(BS_C "," BS_SHORT), "/bearings/0/c", "needs k"},
        {BS_UNIT("\"m\":[[1,0],[0,1]]," BS_SHORT), "/bearings/0/m", "needs k"},
        {BS_UNIT(BS_TAB "," BS_C "," BS_SHORT), "/bearings/0/c", "give c in its rows"},
        {BS_UNIT("\"speed_table\":[]," BS_SHORT), "/bearings/0/speed_table", "at least one"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        u = NULL;
        core_code rc = api_unit_parse(bad[i].unit, strlen(bad[i].unit), &u, &rep);
        int hit = 0;
        for (size_t e = 0; e < rep.n; e++)
            hit |= strcmp(rep.errors[e].where, bad[i].ptr) == 0 &&
                   strstr(rep.errors[e].detail, bad[i].substr) != NULL;
        T_CHECK(rc != CORE_OK && u == NULL);
        if (!hit)
            t_fail(__FILE__, __LINE__, "bad unit", "case %zu: want %s '%s', first %s '%s'", i,
                   bad[i].ptr, bad[i].substr, rep.n ? rep.errors[0].where : "",
                   rep.n ? rep.errors[0].detail : "");
        api_unit_destroy(u);
    }
}

/* One modal result's first damped frequency and the number of bearing_coefficients. */
static void bs_modal(const char *unit, const char *req, double *f0, int *n_coef)
{
    char *out = bs_run(unit, req);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *m0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "modes"), 0);
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(m0, "natural_freq_hz");
    if (!f)
        f = cJSON_GetObjectItemCaseSensitive(m0, "freq_hz");
    *f0 = cJSON_IsNumber(f) ? f->valuedouble : NAN;
    *n_coef = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients"));
    cJSON_Delete(doc);
    api_free(out);
}

/* Modal runs: "typed" with geometry + speed_table = the same table without geometry;
 * "computed" with a typed table beside the geometry = the geometry alone (the computed table
 * replaces the typed one). */
T_TEST(bearingsource_modal_typed_table_and_computed)
{
    static const char req_t[] = "{\"type\":\"modal\",\"speed_rpm\":1500,\"bearings\":\"typed\"}";
    static const char req_c[] = "{\"type\":\"modal\",\"speed_rpm\":1500}";
    double f_typed_geom, f_typed_plain, f_comp_tab, f_comp_geom;
    int n1, n2, n3, n4;
    bs_modal(BS_UNIT(BS_TAB "," BS_SHORT), req_t, &f_typed_geom, &n1);
    bs_modal(BS_UNIT(BS_TAB), req_c, &f_typed_plain, &n2);
    bs_modal(BS_UNIT(BS_TAB "," BS_SHORT), req_c, &f_comp_tab, &n3);
    bs_modal(BS_UNIT(BS_SHORT), req_c, &f_comp_geom, &n4);
    T_CHECK(isfinite(f_typed_geom) && isfinite(f_comp_geom));
    T_CHECK_REL(f_typed_geom, f_typed_plain, 1e-12);
    T_CHECK_REL(f_comp_tab, f_comp_geom, 1e-12);
    T_CHECK(fabs(f_comp_tab / f_typed_geom - 1) > 1e-3);
    T_CHECK_EQ(n1, 0);
    T_CHECK_EQ(n2, 0);
    T_CHECK_EQ(n3, 1);
    T_CHECK_EQ(n4, 1);
}

/* The job (or check) refuses the request with errors at pointer ptr containing substr. */
static void bs_refuse(
    const char *unit, const char *req, const char *ptr, const char *s1, const char *s2, int line)
{
    for (int check = 0; check < 2; check++) {
        api_job *job = NULL;
        api_report rep;
        core_code rc = check
                           ? api_job_check_with_data(unit, strlen(unit), req, strlen(req), NULL,
                                                     NULL, &job, &rep, NULL)
                           : api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL);
        int hit = 0;
        for (size_t i = 0; i < rep.n; i++)
            hit |= strcmp(rep.errors[i].where, ptr) == 0 && strstr(rep.errors[i].detail, s1) &&
                   strstr(rep.errors[i].detail, s2);
        if (rc == CORE_OK || job || !hit || rep.code != API_E_SCHEMA)
            t_fail(__FILE__, line, "bs_refuse", "want %s '%s'; got rc %d first %s '%s'", ptr, s1,
                   (int)rc, rep.n ? rep.errors[0].where : "", rep.n ? rep.errors[0].detail : "");
        else
            t_pass();
        api_job_destroy(job);
    }
}

/* 422 at POST: "typed" with a geometry bearing that has no typed coefficients, bad values. */
T_TEST(bearingsource_request_errors)
{
    static const char geom_only[] = BS_UNIT(BS_SHORT);
    static const char *const types[] = {
        "{\"type\":\"modal\",\"speed_rpm\":1500,\"bearings\":\"typed\"}",
        "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":900,\"steps\":3},"
        "\"bearings\":\"typed\"}",
        "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":10,\"to\":900,\"steps\":3},"
        "\"bearings\":\"typed\"}",
        "{\"type\":\"static\",\"speed_rpm\":1500,\"bearings\":\"typed\"}",
    };
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        bs_refuse(geom_only, types[i], "/bearings", "'guide'", "no typed coefficients", __LINE__);
    bs_refuse(geom_only, "{\"type\":\"modal\",\"speed_rpm\":1500,\"bearings\":\"guessed\"}",
              "/bearings", "'computed' or 'typed'", "guessed", __LINE__);
    bs_refuse(geom_only, "{\"type\":\"modal\",\"speed_rpm\":1500,\"bearings\":1}", "/bearings", "",
              "", __LINE__);
    /* bearing_coefficients always computes: the member is unknown there */
    bs_refuse(geom_only,
              "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500,\"bearings\":\"typed\"}",
              "/bearings", "unknown member", "", __LINE__);
    /* units without geometry accept both values (nothing to compute either way) */
    static const char plain[] = BS_UNIT(BS_K "," BS_C);
    double f1, f2;
    int n1, n2;
    bs_modal(plain, "{\"type\":\"modal\",\"speed_rpm\":1500,\"bearings\":\"typed\"}", &f1, &n1);
    bs_modal(plain, "{\"type\":\"modal\",\"speed_rpm\":1500,\"bearings\":\"computed\"}", &f2, &n2);
    T_CHECK(isfinite(f1));
    T_CHECK_REL(f1, f2, 0);
}

/* api_bearing_job_create itself refuses "typed" for an untyped geometry bearing (a sweep's
 * edited unit reaches it without api_request_parse having seen that unit). */
T_TEST(bearingsource_job_create_typed_guard)
{
    static const char geom_only[] = BS_UNIT(BS_SHORT);
    api_report rep;
    api_unit *u = NULL;
    T_CHECK_EQ(api_unit_parse(geom_only, strlen(geom_only), &u, &rep), CORE_OK);
    core_model *model = NULL;
    T_CHECK(u && core_model_create(api_unit_core(u), &model, NULL) == CORE_OK);
    double om = 157.0796, rpm = 1500;
    api_request req;
    memset(&req, 0, sizeof req);
    req.type = API_ANALYSIS_MODAL;
    req.n_speeds = 1;
    req.omegas = &om;
    req.speeds_rpm = &rpm;
    req.bearings = API_BEARINGS_TYPED;
    api_bearing_job *bj = (api_bearing_job *)&req; /* must be reset to NULL */
    api_report_init(&rep);
    core_code rc = u && model ? api_bearing_job_create(u, &req, &model, &bj, &rep) : CORE_E_INVALID;
    T_CHECK(rc != CORE_OK);
    T_CHECK(bj == NULL);
    T_CHECK(rep.n == 1 && strcmp(rep.errors[0].where, "/bearings") == 0 &&
            strstr(rep.errors[0].detail, "no typed coefficients"));
    core_model_destroy(model);
    api_unit_destroy(u);
}
