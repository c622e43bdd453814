/* tests/api/test_result.c — core results -> JSON (api/result.c) on hand-filled core
 * structs: unit conversions, shapes, overdamped roots, refusal of non-finite numbers. */
#include <cjson/cJSON.h>
#include <complex.h>
#include <math.h>
#include <string.h>

#include "api/job.h"
#include "api/result.h"
#include "api/unit.h"
#include "core/mem.h"
#include "tests/t.h"

#define R_PI 3.14159265358979323846

static const char unit3[] =
    "{\"materials\": {\"s\": {\"E\": 2.1e11, \"nu\": 0.3, \"rho\": 7850}},"
    " \"shaft\": {\"sections\": [{\"length\": 1.35, \"outer_diameter\": 0.1, \"material\": \"s\","
    " \"elements\": 2}]},"
    " \"bearings\": [{\"z\": 0, \"k\": [[1e7, 0], [0, 1e7]]},"
    "                {\"name\": \"lower\", \"z\": 1.35, \"k\": [[1e7, 0], [0, 1e7]]}]}";

typedef struct fixture {
    api_unit *unit;
    core_model *model;
    core_modes *modes;
} fixture;

static int setup(fixture *f)
{
    memset(f, 0, sizeof *f);
    api_report rep;
    if (api_unit_parse(unit3, strlen(unit3), &f->unit, &rep) != CORE_OK)
        return 0;
    if (core_model_create(api_unit_core(f->unit), &f->model, NULL) != CORE_OK)
        return 0;
    f->modes = core_modes_create(core_model_n_dof(f->model), core_model_n_nodes(f->model), 2, NULL);
    return f->modes != NULL;
}

static void teardown(fixture *f)
{
    core_modes_destroy(f->modes);
    core_model_destroy(f->model);
    api_unit_destroy(f->unit);
}

/* One mode with damped frequency 3.385 Hz, zeta 0.0237 and a known shape. */
static void fill_mode(core_modes *ms)
{
    core_mode *m = &ms->modes[0];
    ms->n_modes = 1;
    ms->stable = 1;
    double wn = 2 * R_PI * 3.385 / sqrt(1 - 0.0237 * 0.0237);
    m->wd = 2 * R_PI * 3.385;
    m->wn = wn;
    m->zeta = 0.0237;
    m->lambda = -0.0237 * wn + I * m->wd;
    m->logdec = 2 * R_PI * 0.0237 / sqrt(1 - 0.0237 * 0.0237);
    m->whirl = CORE_WHIRL_BACKWARD;
    m->whirl_ratio = -0.8125;
    for (size_t i = 0; i < ms->n_dof; i++)
        m->shape[i] = 0.125 * (double)i - 0.375 * I;
    for (size_t i = 0; i < ms->n_nodes; i++)
        m->node_whirl_ratio[i] = -0.5 - 0.0625 * (double)i;
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

T_TEST(result_modal_values)
{
    fixture f;
    T_CHECK(setup(&f));
    fill_mode(f.modes);
    f.modes->n_overdamped = 3;
    f.modes->overdamped[0] = 0;                /* a root at the origin */
    f.modes->overdamped[1] = -310.5;           /* real */
    f.modes->overdamped[2] = -30.25 + 1.5 * I; /* zeta >= 0.99 pair */
    char *json = NULL;
    T_CHECK_EQ(api_result_modal(f.modes, f.model, 203.5, &json, NULL), CORE_OK);
    cJSON *doc = cJSON_Parse(json);
    T_CHECK(doc != NULL);
    T_CHECK_REL(num(doc, "speed_rpm"), 203.5, 0);
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(doc, "stable")));
    const cJSON *nodes = cJSON_GetObjectItemCaseSensitive(doc, "nodes");
    T_CHECK_EQ(cJSON_GetArraySize(nodes), 3); /* 2 elements */
    T_CHECK_REL(num(cJSON_GetArrayItem(nodes, 2), "z"), 1.35, 1e-15);
    T_CHECK_EQ((long)num(cJSON_GetArrayItem(nodes, 2), "index"), 2);
    const cJSON *m = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "modes"), 0);
    T_CHECK_EQ((long)num(m, "index"), 1);
    T_CHECK_REL(num(m, "freq_hz"), 3.385, 1e-14);
    T_CHECK_REL(num(m, "freq_rpm"), 3.385 * 60, 1e-14);
    T_CHECK_REL(num(m, "natural_freq_hz"), 3.385 / sqrt(1 - 0.0237 * 0.0237), 1e-14);
    T_CHECK_REL(num(m, "damping_ratio"), 0.0237, 0);
    T_CHECK_REL(num(m, "whirl_ratio"), -0.8125, 0);
    T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(m, "whirl")->valuestring, "backward");
    /* Node 1's DOFs are 4..7: x = 0.5 - 0.375i, y = 0.625 - 0.375i, rx, ry. */
    const cJSON *s1 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(m, "shape"), 1);
    T_CHECK_REL(num(s1, "z"), 0.675, 1e-15);
    T_CHECK_REL(num(cJSON_GetObjectItemCaseSensitive(s1, "x"), "re"), 0.5, 0);
    T_CHECK_REL(num(cJSON_GetObjectItemCaseSensitive(s1, "x"), "im"), -0.375, 0);
    T_CHECK_REL(num(cJSON_GetObjectItemCaseSensitive(s1, "y"), "re"), 0.625, 0);
    T_CHECK_REL(num(cJSON_GetObjectItemCaseSensitive(s1, "rx"), "re"), 0.75, 0);
    T_CHECK_REL(num(cJSON_GetObjectItemCaseSensitive(s1, "ry"), "re"), 0.875, 0);
    T_CHECK_REL(num(s1, "whirl_ratio"), -0.5625, 0);
    const cJSON *od = cJSON_GetObjectItemCaseSensitive(doc, "overdamped");
    T_CHECK_EQ(cJSON_GetArraySize(od), 3);
    T_CHECK_REL(num(cJSON_GetArrayItem(od, 0), "damping_ratio"), 1, 0); /* documented limit */
    T_CHECK_REL(num(cJSON_GetArrayItem(od, 1), "sigma"), -310.5, 0);
    T_CHECK_REL(num(cJSON_GetArrayItem(od, 1), "natural_freq_hz"), 310.5 / (2 * R_PI), 1e-14);
    T_CHECK_REL(num(cJSON_GetArrayItem(od, 1), "damping_ratio"), 1, 1e-15);
    T_CHECK_REL(num(cJSON_GetArrayItem(od, 2), "damping_ratio"), 30.25 / hypot(30.25, 1.5), 1e-14);
    cJSON_Delete(doc);
    api_free(json);
    teardown(&f);
}

T_TEST(result_refuses_nonfinite)
{
    fixture f;
    T_CHECK(setup(&f));
    fill_mode(f.modes);
    f.modes->modes[0].zeta = NAN;
    char *json = (char *)"x";
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_result_modal(f.modes, f.model, 100, &json, &err), CORE_E_NONFINITE);
    T_CHECK(json == NULL);
    T_CHECK(strstr(err.detail, "damping_ratio") != NULL);
    T_CHECK(strstr(err.detail, "mode 1") != NULL);
    fill_mode(f.modes);
    f.modes->modes[0].shape[5] = INFINITY; /* node 1, y */
    core_err_clear(&err);
    T_CHECK_EQ(api_result_modal(f.modes, f.model, 100, &json, &err), CORE_E_NONFINITE);
    fill_mode(f.modes);
    core_err_clear(&err);
    T_CHECK_EQ(api_result_modal(f.modes, f.model, NAN, &json, &err), CORE_E_NONFINITE);
    T_CHECK(strstr(err.detail, "speed_rpm") != NULL);
    teardown(&f);
}

T_TEST(result_errors)
{
    fixture f;
    T_CHECK(setup(&f));
    fill_mode(f.modes);
    /* modes of another model (different node count) */
    core_modes *other = core_modes_create(8, 2, 1, NULL);
    char *json = NULL;
    T_CHECK_EQ(api_result_modal(other, f.model, 100, &json, NULL), CORE_E_INTERNAL);
    core_modes_destroy(other);
    /* the one core_malloc of a result (the copy of the printed text) fails */
    core_err err;
    core_err_clear(&err);
    core_fault_arm(1);
    T_CHECK_EQ(api_result_modal(f.modes, f.model, 100, &json, &err), CORE_E_NOMEM);
    core_fault_arm(0);
    T_CHECK(json == NULL);
    T_CHECK_EQ(err.code, CORE_E_NOMEM);
    /* an unbalance point off the mesh */
    double om[1] = {52.36};
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(f.model, om, 1, &ub, NULL), CORE_OK);
    api_result_point pt = {"far away", 99};
    double rpm[1] = {500};
    T_CHECK_EQ(api_result_unbalance(ub, f.model, rpm, 1, &pt, &json, NULL), CORE_E_INVALID);
    T_CHECK(json == NULL);
    /* solved, the bearings are reported by name, the unnamed one by its default name */
    T_CHECK_EQ(core_unbalance_run_range(ub, 0, 1, NULL, NULL, NULL), CORE_OK);
    pt.node = 1;
    T_CHECK_EQ(api_result_unbalance(ub, f.model, rpm, 1, &pt, &json, NULL), CORE_OK);
    cJSON *doc = cJSON_Parse(json);
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(doc, "bearings");
    T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(b, 0), "name")->valuestring,
                "bearing 1");
    T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(b, 1), "name")->valuestring,
                "lower");
    cJSON_Delete(doc);
    api_free(json);
    core_unbalance_destroy(ub);
    teardown(&f);

    char name[64];
    api_component_name(name, sizeof name, "", "rigid body", 2);
    T_CHECK_STR(name, "rigid body 3");
    api_component_name(name, sizeof name, "runner", "rigid body", 2);
    T_CHECK_STR(name, "runner");
}
