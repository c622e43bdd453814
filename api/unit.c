/* api/unit.c — unit JSON (docs/API.md "Unit definition") -> core_unit in SI, with every
 * validation rule of the contract (see api/unit.h). All errors of a document are collected,
 * each at its JSON Pointer; nothing partial survives a failure. */
#include "api/unit.h"
#include "api/unit_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/bearing_int.h"
#include "api/json_check.h"
#include "api/units.h"
#include "core/fe.h"
#include "core/mem.h"

/* ---- small helpers ------------------------------------------------------------------ */

int api_unit_has_member(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key) != NULL;
}

void api_unit_copy_name(char *dst, size_t cap, const char *src)
{
    snprintf(dst, cap, "%s", src ? src : "");
}

/* "bearing 'upper guide'" or, unnamed, "bearing /bearings/1" — for sentences. */
void api_unit_label(char *dst, size_t cap, const char *kind, const char *name, const char *ptr)
{
    if (name && name[0])
        snprintf(dst, cap, "%s '%s'", kind, name);
    else
        snprintf(dst, cap, "%s %s", kind, ptr);
}

/* A position must lie on the shaft, [0, L] (skipped when L is unknown). L is a sum of
 * decimal lengths (0.7 + 0.1 < 0.8 in binary), so a position within 1e-9 L of an end counts
 * as that end and is clamped onto it: core sees z in [0, L] exactly. */
void api_unit_check_z(api_unit_ctx *c, const char *ptr, const char *key, double *z, const char *who)
{
    if (!c->have_length)
        return;
    double tol = 1e-9 * c->length;
    if (*z >= -tol && *z <= c->length + tol) {
        *z = *z < 0 ? 0 : *z > c->length ? c->length : *z;
        return;
    }
    api_json_error(c->rep, ptr, key,
                   "must be within [0, %g]" API_DETAIL_SEP
                   "%s lies outside the shaft (z = %g m, shaft length %g m)",
                   c->length, who, *z, c->length);
}

/* Reject a non-object item (adds "must be an object"); 1 when it is one. */
int api_unit_want_object(api_unit_ctx *c, const cJSON *item, const char *ptr)
{
    if (cJSON_IsObject(item))
        return 1;
    api_json_error(c->rep, ptr, NULL, "must be an object");
    return 0;
}

/* A 2x2 matrix [[xx, xy], [yx, yy]] -> m[row][col]. diag_nonneg: direct coefficients of a
 * stiffness or damping matrix must be >= 0. Returns 1 when fully valid. */
int api_unit_parse_matrix(
    api_unit_ctx *c, const cJSON *item, const char *ptr, double m[2][2], int diag_nonneg)
{
    static const char msg[] = "must be a 2x2 matrix [[xx, xy], [yx, yy]]";
    if (!cJSON_IsArray(item) || cJSON_GetArraySize(item) != 2) {
        api_json_error(c->rep, ptr, NULL, "%s", msg);
        return 0;
    }
    int ok = 1;
    for (int r = 0; r < 2; r++) {
        const cJSON *row = cJSON_GetArrayItem(item, r);
        char rp[API_PTR_MAX];
        api_ptr_index(rp, ptr, (size_t)r);
        if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != 2) {
            api_json_error(c->rep, rp, NULL, "%s", msg);
            ok = 0;
            continue;
        }
        for (int k = 0; k < 2; k++) {
            char ep[API_PTR_MAX];
            api_ptr_index(ep, rp, (size_t)k);
            double v;
            if (api_json_number_value(cJSON_GetArrayItem(row, k), ep, API_ANY, &v, c->rep) !=
                API_GOT_OK) {
                ok = 0;
                continue;
            }
            if (diag_nonneg && r == k && v < 0) {
                api_json_error(c->rep, ep, NULL, "direct coefficient must be >= 0 (got %g)", v);
                ok = 0;
                continue;
            }
            m[r][k] = v;
        }
    }
    return ok;
}

/* Optional matrix member key of obj. */
void api_unit_get_matrix(api_unit_ctx *c,
                         const cJSON *obj,
                         const char *ptr,
                         const char *key,
                         double m[2][2],
                         int diag_nonneg)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!item)
        return;
    char p[API_PTR_MAX];
    api_ptr_key(p, ptr, key);
    api_unit_parse_matrix(c, item, p, m, diag_nonneg);
}

/* ---- materials ---------------------------------------------------------------------- */

static void parse_materials(api_unit_ctx *c, const cJSON *obj)
{
    static const char *const allowed[] = {"E", "nu", "G", "rho"};
    const char *ptr = "/materials";
    size_t n = 0;
    for (const cJSON *m = obj->child; m; m = m->next)
        n++;
    if (n > API_MAX_MATERIALS) {
        api_json_error(c->rep, ptr, NULL, "must have at most %d entries (got %zu)",
                       API_MAX_MATERIALS, n);
        return;
    }
    for (const cJSON *m = obj->child; m; m = m->next) {
        const char *key = m->string ? m->string : "";
        char mp[API_PTR_MAX];
        api_ptr_key(mp, ptr, key);
        int dup = 0;
        for (size_t j = 0; j < c->n_mats; j++)
            dup |= strcmp(c->mats[j].name, key) == 0;
        if (dup) {
            api_json_error(c->rep, mp, NULL, "duplicate member '%s'", key);
            continue;
        }
        if (strlen(key) > CORE_NAME_MAX - 1 || !api_utf8_valid(key))
            api_json_error(c->rep, mp, NULL,
                           "material name must be valid UTF-8 of at most %d bytes",
                           CORE_NAME_MAX - 1);
        api_unit_material *mat = &c->mats[c->n_mats++];
        mat->name = key;
        mat->E = mat->G = mat->rho = 0;
        if (!api_unit_want_object(c, m, mp))
            continue;
        api_json_check_members(m, mp, allowed, sizeof allowed / sizeof allowed[0], c->rep);
        double nu = 0, g = 0;
        api_json_get_number(m, mp, "E", API_REQUIRED, API_POSITIVE, &mat->E, c->rep);
        api_json_get_number(m, mp, "rho", API_REQUIRED, API_NONNEG, &mat->rho, c->rep);
        api_got got_nu = api_json_get_number(m, mp, "nu", API_OPTIONAL, API_ANY, &nu, c->rep);
        api_got got_g = api_json_get_number(m, mp, "G", API_OPTIONAL, API_POSITIVE, &g, c->rep);
        if (got_nu == API_GOT_OK && !(nu > -1 && nu < 0.5)) {
            api_json_error(c->rep, mp, "nu", "must be in (-1, 0.5) (got %g)", nu);
            got_nu = API_GOT_BAD;
        }
        if (got_nu == API_GOT_ABSENT && got_g == API_GOT_ABSENT)
            api_json_error(c->rep, mp, NULL, "needs nu or G");
        if (got_g == API_GOT_OK) /* G wins when both are given (docs/API.md) */
            mat->G = g;
        else if (got_nu == API_GOT_OK)
            mat->G = mat->E / (2.0 * (1.0 + nu));
    }
}

static const api_unit_material *find_material(const api_unit_ctx *c, const char *name)
{
    for (size_t i = 0; i < c->n_mats; i++)
        if (strcmp(c->mats[i].name, name) == 0)
            return &c->mats[i];
    return NULL;
}

/* ---- shaft -------------------------------------------------------------------------- */

/* One section; returns 1 when its length is valid (for the shaft length). */
static int parse_section(api_unit_ctx *c, const cJSON *item, const char *ptr, core_section *s)
{
    static const char *const allowed[] = {"length", "outer_diameter", "inner_diameter", "material",
                                          "elements"};
    if (!api_unit_want_object(c, item, ptr))
        return 0;
    api_json_check_members(item, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    api_got got_len =
        api_json_get_number(item, ptr, "length", API_REQUIRED, API_POSITIVE, &s->length, c->rep);
    api_got got_od = api_json_get_number(item, ptr, "outer_diameter", API_REQUIRED, API_POSITIVE,
                                         &s->outer_diameter, c->rep);
    s->inner_diameter = 0;
    api_got got_id = api_json_get_number(item, ptr, "inner_diameter", API_OPTIONAL, API_NONNEG,
                                         &s->inner_diameter, c->rep);
    if (got_od == API_GOT_OK && got_id == API_GOT_OK && s->inner_diameter >= s->outer_diameter)
        api_json_error(c->rep, ptr, "inner_diameter",
                       "must be less than outer_diameter (%g m; got %g m)", s->outer_diameter,
                       s->inner_diameter);
    const char *mname = NULL;
    if (api_json_get_string(item, ptr, "material", API_REQUIRED, 0, &mname, c->rep) == API_GOT_OK) {
        const api_unit_material *mat = find_material(c, mname);
        if (!mat) {
            api_json_error(c->rep, ptr, "material", "unknown material '%.80s'", mname);
        } else {
            s->E = mat->E;
            s->G = mat->G;
            s->rho = mat->rho;
        }
    }
    long el = 1;
    api_json_get_integer(item, ptr, "elements", API_OPTIONAL, 1, API_MAX_ELEMENTS_PER_SECTION, &el,
                         c->rep);
    s->elements = (size_t)el;
    return got_len == API_GOT_OK;
}

static void parse_shaft(api_unit_ctx *c, const cJSON *obj)
{
    static const char *const allowed[] = {"theory", "sections", "rotary_inertia", "mass"};
    const char *ptr = "/shaft";
    api_json_check_members(obj, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    const char *theory = NULL;
    c->unit->u.theory = CORE_THEORY_TIMOSHENKO;
    if (api_json_get_string(obj, ptr, "theory", API_OPTIONAL, 0, &theory, c->rep) == API_GOT_OK) {
        if (strcmp(theory, "timoshenko") == 0)
            c->unit->u.theory = CORE_THEORY_TIMOSHENKO;
        else if (strcmp(theory, "euler-bernoulli") == 0)
            c->unit->u.theory = CORE_THEORY_EULER_BERNOULLI;
        else
            api_json_error(c->rep, ptr, "theory",
                           "must be 'timoshenko' or 'euler-bernoulli' (got '%.60s')", theory);
    }
    /* The thesis' simplest FE model: no rotary inertia (and so no gyroscopics), and a
     * lumped-mass option (core/fe_int.h core_fe_shaft_element). */
    const cJSON *ri = cJSON_GetObjectItemCaseSensitive(obj, "rotary_inertia");
    if (ri && !cJSON_IsBool(ri))
        api_json_error(c->rep, ptr, "rotary_inertia", "must be true or false");
    c->unit->u.no_rotary_inertia = ri && cJSON_IsFalse(ri);
    const char *mass = NULL;
    c->unit->u.shaft_mass = CORE_MASS_CONSISTENT;
    if (api_json_get_string(obj, ptr, "mass", API_OPTIONAL, 0, &mass, c->rep) == API_GOT_OK) {
        if (strcmp(mass, "lumped") == 0)
            c->unit->u.shaft_mass = CORE_MASS_LUMPED;
        else if (strcmp(mass, "consistent") != 0)
            api_json_error(c->rep, ptr, "mass", "must be 'consistent' or 'lumped' (got '%.60s')",
                           mass);
    }
    const cJSON *arr = NULL;
    size_t n = 0;
    if (api_json_get_array(obj, ptr, "sections", API_REQUIRED, API_MAX_SECTIONS, &arr, &n,
                           c->rep) != API_GOT_OK)
        return;
    if (n == 0) {
        api_json_error(c->rep, ptr, "sections", "must have at least one section");
        return;
    }
    c->unit->sections = core_calloc(n, sizeof *c->unit->sections);
    if (!c->unit->sections) {
        c->oom = 1;
        return;
    }
    c->unit->u.sections = c->unit->sections;
    c->unit->u.n_sections = n;
    int all_len = 1;
    double length = 0;
    size_t elements = 0;
    size_t i = 0;
    for (const cJSON *item = arr->child; item; item = item->next, i++) {
        char sp[API_PTR_MAX];
        api_ptr_index(sp, "/shaft/sections", i);
        if (parse_section(c, item, sp, &c->unit->sections[i]))
            length += c->unit->sections[i].length;
        else
            all_len = 0;
        elements += c->unit->sections[i].elements;
    }
    if (elements > API_MAX_ELEMENTS)
        api_json_error(c->rep, ptr, "sections",
                       "too many elements in total (%zu; at most %d per shaft)", elements,
                       API_MAX_ELEMENTS);
    c->have_length = all_len;
    c->length = length;
}

/* ---- the document ------------------------------------------------------------------- */

/* Design speeds (issue 17, docs/separation_margins.md): "operating_speed_range_rpm"
 * {"min", "max"} with 0 < min <= max holding the rated speed, and "runaway_speed_rpm" (the
 * speed the unit reaches with full gate and no load), at least the top of the operating
 * range and the rated speed. */
static void parse_design_speeds(api_unit_ctx *c, const cJSON *root, double rated_rpm)
{
    static const char *const range_allowed[] = {"min", "max"};
    const char *rp = "/operating_speed_range_rpm";
    api_unit *un = c->unit;
    const cJSON *r = NULL;
    if (api_json_get_object(root, "", "operating_speed_range_rpm", API_OPTIONAL, &r, c->rep) ==
        API_GOT_OK) {
        api_json_check_members(r, rp, range_allowed, 2, c->rep);
        double lo = 0, hi = 0;
        api_got gl = api_json_get_number(r, rp, "min", API_REQUIRED, API_POSITIVE, &lo, c->rep);
        api_got gh = api_json_get_number(r, rp, "max", API_REQUIRED, API_POSITIVE, &hi, c->rep);
        if (gl == API_GOT_OK && gh == API_GOT_OK) {
            if (hi < lo)
                api_json_error(c->rep, rp, "max", "must be at least min (%g rpm; got %g rpm)", lo,
                               hi);
            else if (rated_rpm > 0 && (rated_rpm < lo || rated_rpm > hi))
                api_json_error(c->rep, rp, NULL,
                               "must hold rated_speed_rpm (%g rpm; got %g to %g rpm)", rated_rpm,
                               lo, hi);
            else {
                un->op_min_rpm = lo;
                un->op_max_rpm = hi;
            }
        }
    }
    double ra = 0;
    if (api_json_get_number(root, "", "runaway_speed_rpm", API_OPTIONAL, API_POSITIVE, &ra,
                            c->rep) == API_GOT_OK) {
        double top = fmax(rated_rpm, un->op_max_rpm);
        if (ra < top)
            api_json_error(c->rep, "", "runaway_speed_rpm",
                           "must be at least the rated speed and the top of the operating range "
                           "(%g rpm; got %g rpm)",
                           top, ra);
        else
            un->runaway_rpm = ra;
    }
}

static void parse_root(api_unit_ctx *c, const cJSON *root)
{
    static const char *const allowed[] = {"name",
                                          "rated_speed_rpm",
                                          "materials",
                                          "shaft",
                                          "rigid_bodies",
                                          "bearings",
                                          "generator",
                                          "turbine",
                                          "damping",
                                          "id",
                                          "revision",
                                          "created_at",
                                          "updated_at",
                                          "description",
                                          "operating_speed_range_rpm",
                                          "runaway_speed_rpm"};
    core_unit *u = &c->unit->u;
    api_json_check_members(root, "", allowed, sizeof allowed / sizeof allowed[0], c->rep);
    /* "description": free text on where the data come from (examples/ cite their papers);
     * checked for type and size, not used by the numerics. */
    const char *description = NULL;
    (void)api_json_get_string(root, "", "description", API_OPTIONAL, API_MAX_DESCRIPTION,
                              &description, c->rep);
    const char *name = NULL;
    if (api_json_get_string(root, "", "name", API_OPTIONAL, sizeof u->name - 1, &name, c->rep) ==
        API_GOT_OK)
        api_unit_copy_name(u->name, sizeof u->name, name);
    double rpm = 0;
    if (api_json_get_number(root, "", "rated_speed_rpm", API_OPTIONAL, API_POSITIVE, &rpm,
                            c->rep) == API_GOT_OK)
        u->rated_speed = api_rpm_to_rad_s(rpm);
    parse_design_speeds(c, root, rpm);
    const cJSON *obj = NULL;
    if (api_json_get_object(root, "", "materials", API_REQUIRED, &obj, c->rep) == API_GOT_OK)
        parse_materials(c, obj);
    if (api_json_get_object(root, "", "shaft", API_REQUIRED, &obj, c->rep) == API_GOT_OK)
        parse_shaft(c, obj);
    if (c->oom)
        return;
    api_unit_parse_components(c, root, "rigid_bodies");
    if (c->oom)
        return;
    api_unit_parse_components(c, root, "bearings");
    if (c->oom)
        return;
    api_unit_check_names(c);
    if (api_json_get_object(root, "", "generator", API_OPTIONAL, &obj, c->rep) == API_GOT_OK)
        api_unit_parse_generator(c, obj);
    if (api_json_get_object(root, "", "turbine", API_OPTIONAL, &obj, c->rep) == API_GOT_OK)
        api_unit_parse_turbine(c, obj);
    if (api_json_get_object(root, "", "damping", API_OPTIONAL, &obj, c->rep) == API_GOT_OK)
        api_unit_parse_damping(c, obj);
}

core_code api_unit_parse_tree(cJSON *root, api_unit **out, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    if (!out)
        return api_report_add(rep, CORE_E_INVALID, "", "no output pointer");
    *out = NULL;
    if (!cJSON_IsObject(root))
        return api_report_add(rep, API_E_SCHEMA, "", "a unit must be a JSON object");
    core_code rc = CORE_OK;
    api_unit_ctx *c = core_calloc(1, sizeof *c);
    if (!c)
        goto oom;
    c->rep = rep;
    c->unit = core_calloc(1, sizeof *c->unit);
    if (!c->unit)
        goto oom;
    parse_root(c, root);
    if (c->oom)
        goto oom;
    if (rep->n > 0 || rep->n_dropped > 0) {
        rc = rep->code;
        goto exit;
    }
    *out = c->unit;
    c->unit = NULL;
    goto exit;
oom:
    api_report_init(rep);
    rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory while reading the unit");
exit:
    if (c)
        api_unit_destroy(c->unit);
    core_free(c);
    return rc;
}

core_code api_unit_parse(const char *body, size_t len, api_unit **out, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    if (out)
        *out = NULL;
    cJSON *root = api_json_parse(body, len, rep);
    if (!root)
        return rep->code;
    core_code rc = api_unit_parse_tree(root, out, rep);
    cJSON_Delete(root);
    return rc;
}

void api_unit_destroy(api_unit *unit)
{
    if (!unit)
        return;
    for (size_t i = 0; i < API_MAX_BEARINGS; i++)
        core_free(unit->tables[i]);
    core_free(unit->bearings);
    core_free(unit->bodies);
    core_free(unit->sections);
    core_free(unit);
}

const core_unit *api_unit_core(const api_unit *unit)
{
    return unit ? &unit->u : NULL;
}

void api_unit_design_speeds(const api_unit *unit,
                            double *op_min_rpm,
                            double *op_max_rpm,
                            double *runaway_rpm)
{
    *op_min_rpm = unit ? unit->op_min_rpm : 0;
    *op_max_rpm = unit ? unit->op_max_rpm : 0;
    *runaway_rpm = unit ? unit->runaway_rpm : 0;
}

const char *api_unit_name(const api_unit *unit)
{
    return unit ? unit->u.name : "";
}

core_code api_unit_set_bearing_table(api_unit *unit, size_t b, core_bearing_coef *rows, size_t n)
{
    if (!unit || b >= unit->u.n_bearings || n == 0 ||
        (unit->tables[b] && !unit->bearings[b].geometry)) {
        core_free(rows);
        return CORE_E_INVALID;
    }
    core_free(unit->tables[b]); /* a typed table beside a geometry: the computed one wins */
    unit->tables[b] = rows;
    unit->bearings[b].table = rows;
    unit->bearings[b].n_table = n;
    return CORE_OK;
}

int api_unit_bearing_typed(const api_unit *unit, size_t b)
{
    return unit && b < unit->u.n_bearings && unit->typed[b];
}

size_t api_unit_component_node(const api_unit *unit, const core_model *model, const char *name)
{
    const core_unit *u = &unit->u;
    size_t node = (size_t)-1;
    for (size_t i = 0; i < u->n_bodies && node == (size_t)-1; i++)
        if (strcmp(u->bodies[i].name, name) == 0)
            node = core_model_body_node(model, i);
    for (size_t i = 0; i < u->n_bearings && node == (size_t)-1; i++)
        if (strcmp(u->bearings[i].name, name) == 0)
            node = core_model_bearing_node(model, i);
    if (node == (size_t)-1 && u->has_generator && strcmp(name, "generator") == 0)
        node = core_model_generator_node(model);
    if (node == (size_t)-1 && u->has_turbine && strcmp(name, "turbine") == 0)
        node = core_model_turbine_node(model);
    return node;
}
