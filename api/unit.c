/* api/unit.c — unit JSON (docs/API.md "Unit definition") -> core_unit in SI, with every
 * validation rule of the contract (see api/unit.h). All errors of a document are collected,
 * each at its JSON Pointer; nothing partial survives a failure. */
#include "api/unit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/bearing_int.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/support_int.h"
#include "api/units.h"
#include "core/mem.h"
#include "core/ump.h"

struct api_unit {
    core_unit u;
    core_section *sections;
    core_rigid_body *bodies;
    core_bearing *bearings;
    core_bearing_coef *tables[API_MAX_BEARINGS]; /* speed tables, owned (u's are const) */
    core_bearing_geom geoms[API_MAX_BEARINGS];   /* bearing geometries (api/bearing_geom.c) */
    unsigned char typed[API_MAX_BEARINGS];       /* k or speed_table given (api/bearing_int.h) */
    double op_min_rpm, op_max_rpm; /* operating_speed_range_rpm {min, max}; 0 = not given */
    double runaway_rpm;            /* runaway_speed_rpm; 0 = not given */
};

typedef struct material {
    const char *name; /* borrowed from the cJSON tree */
    double E, G, rho;
} material;

typedef struct pctx {
    api_report *rep;
    api_unit *unit;
    int oom;
    int have_length; /* every section length valid: positions can be checked */
    double length;   /* m */
    size_t n_mats;
    material mats[API_MAX_MATERIALS];
} pctx;

/* ---- small helpers ------------------------------------------------------------------ */

static int has_member(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key) != NULL;
}

static void copy_name(char *dst, size_t cap, const char *src)
{
    snprintf(dst, cap, "%s", src ? src : "");
}

/* "bearing 'upper guide'" or, unnamed, "bearing /bearings/1" — for sentences. */
static void label(char *dst, size_t cap, const char *kind, const char *name, const char *ptr)
{
    if (name && name[0])
        snprintf(dst, cap, "%s '%s'", kind, name);
    else
        snprintf(dst, cap, "%s %s", kind, ptr);
}

/* A position must lie on the shaft, [0, L] (skipped when L is unknown). L is a sum of
 * decimal lengths (0.7 + 0.1 < 0.8 in binary), so a position within 1e-9 L of an end counts
 * as that end and is clamped onto it: core sees z in [0, L] exactly. */
static void check_z(pctx *c, const char *ptr, const char *key, double *z, const char *who)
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
static int want_object(pctx *c, const cJSON *item, const char *ptr)
{
    if (cJSON_IsObject(item))
        return 1;
    api_json_error(c->rep, ptr, NULL, "must be an object");
    return 0;
}

/* A 2x2 matrix [[xx, xy], [yx, yy]] -> m[row][col]. diag_nonneg: direct coefficients of a
 * stiffness or damping matrix must be >= 0. Returns 1 when fully valid. */
static int
parse_matrix(pctx *c, const cJSON *item, const char *ptr, double m[2][2], int diag_nonneg)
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
static void get_matrix(
    pctx *c, const cJSON *obj, const char *ptr, const char *key, double m[2][2], int diag_nonneg)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!item)
        return;
    char p[API_PTR_MAX];
    api_ptr_key(p, ptr, key);
    parse_matrix(c, item, p, m, diag_nonneg);
}

/* ---- materials ---------------------------------------------------------------------- */

static void parse_materials(pctx *c, const cJSON *obj)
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
        material *mat = &c->mats[c->n_mats++];
        mat->name = key;
        mat->E = mat->G = mat->rho = 0;
        if (!want_object(c, m, mp))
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

static const material *find_material(const pctx *c, const char *name)
{
    for (size_t i = 0; i < c->n_mats; i++)
        if (strcmp(c->mats[i].name, name) == 0)
            return &c->mats[i];
    return NULL;
}

/* ---- shaft -------------------------------------------------------------------------- */

/* One section; returns 1 when its length is valid (for the shaft length). */
static int parse_section(pctx *c, const cJSON *item, const char *ptr, core_section *s)
{
    static const char *const allowed[] = {"length", "outer_diameter", "inner_diameter", "material",
                                          "elements"};
    if (!want_object(c, item, ptr))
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
        const material *mat = find_material(c, mname);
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

static void parse_shaft(pctx *c, const cJSON *obj)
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

/* ---- components --------------------------------------------------------------------- */

static void parse_name(pctx *c, const cJSON *item, const char *ptr, char *dst)
{
    const char *name = NULL;
    if (api_json_get_string(item, ptr, "name", API_OPTIONAL, CORE_NAME_MAX - 1, &name, c->rep) ==
        API_GOT_OK)
        copy_name(dst, CORE_NAME_MAX, name);
}

static void parse_body(pctx *c, const cJSON *item, const char *ptr, core_rigid_body *b)
{
    static const char *const allowed[] = {"name", "z", "mass", "Jp", "Jt", "unbalance"};
    static const char *const unb_allowed[] = {"eccentricity", "phase_deg"};
    if (!want_object(c, item, ptr))
        return;
    api_json_check_members(item, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    parse_name(c, item, ptr, b->name);
    char who[CORE_NAME_MAX + API_PTR_MAX + 16];
    label(who, sizeof who, "rigid body", b->name, ptr);
    if (api_json_get_number(item, ptr, "z", API_REQUIRED, API_ANY, &b->z, c->rep) == API_GOT_OK)
        check_z(c, ptr, "z", &b->z, who);
    api_json_get_number(item, ptr, "mass", API_REQUIRED, API_NONNEG, &b->mass, c->rep);
    api_json_get_number(item, ptr, "Jp", API_OPTIONAL, API_NONNEG, &b->jp, c->rep);
    api_json_get_number(item, ptr, "Jt", API_OPTIONAL, API_NONNEG, &b->jt, c->rep);
    const cJSON *unb = NULL;
    if (api_json_get_object(item, ptr, "unbalance", API_OPTIONAL, &unb, c->rep) == API_GOT_OK) {
        char up[API_PTR_MAX];
        api_ptr_key(up, ptr, "unbalance");
        api_json_check_members(unb, up, unb_allowed, 2, c->rep);
        api_json_get_number(unb, up, "eccentricity", API_REQUIRED, API_NONNEG, &b->unb_eccentricity,
                            c->rep);
        double deg = 0;
        if (api_json_get_number(unb, up, "phase_deg", API_OPTIONAL, API_ANY, &deg, c->rep) ==
            API_GOT_OK)
            b->unb_phase = api_deg_to_rad(deg);
    }
}

static void
parse_table(pctx *c, const cJSON *arr, size_t n, const char *ptr, core_bearing_coef *rows)
{
    static const char *const allowed[] = {"speed_rpm", "k", "c", "m"};
    double prev = 0;
    int have_prev = 0;
    size_t i = 0;
    for (const cJSON *item = arr->child; item && i < n; item = item->next, i++) {
        char rp[API_PTR_MAX];
        api_ptr_index(rp, ptr, i);
        have_prev = have_prev && i > 0;
        if (!want_object(c, item, rp)) {
            have_prev = 0;
            continue;
        }
        api_json_check_members(item, rp, allowed, sizeof allowed / sizeof allowed[0], c->rep);
        double rpm = 0;
        if (api_json_get_number(item, rp, "speed_rpm", API_REQUIRED, API_NONNEG, &rpm, c->rep) ==
            API_GOT_OK) {
            if (have_prev && !(rpm > prev))
                api_json_error(c->rep, rp, "speed_rpm",
                               "must be greater than the previous row's speed_rpm (%g; rows "
                               "must be strictly ascending)",
                               prev);
            rows[i].omega = api_rpm_to_rad_s(rpm);
            prev = rpm;
            have_prev = 1;
        } else {
            have_prev = 0;
        }
        const cJSON *k = cJSON_GetObjectItemCaseSensitive(item, "k");
        if (!k)
            api_json_error(c->rep, rp, "k", "is required");
        get_matrix(c, item, rp, "k", rows[i].k, 1);
        get_matrix(c, item, rp, "c", rows[i].c, 1);
        get_matrix(c, item, rp, "m", rows[i].m, 0);
    }
}

static void parse_bearing(
    pctx *c, const cJSON *item, const char *ptr, core_bearing *b, core_bearing_coef **table)
{
    static const char *const allowed[] = {
        "name", "z", "k", "c", "m", "speed_table", "geometry", "min_speed_rpm", "support"};
    if (!want_object(c, item, ptr))
        return;
    api_json_check_members(item, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    parse_name(c, item, ptr, b->name);
    char who[CORE_NAME_MAX + API_PTR_MAX + 16];
    label(who, sizeof who, "bearing", b->name, ptr);
    if (api_json_get_number(item, ptr, "z", API_REQUIRED, API_ANY, &b->z, c->rep) == API_GOT_OK)
        check_z(c, ptr, "z", &b->z, who);
    /* issue 6: a support between the bearing and ground, whatever gives the coefficients */
    api_bearing_support_parse(item, ptr, b, c->rep);
    double min_rpm = 0; /* a field of fluid-film bearings (docs/API.md) */
    api_got got_min =
        api_json_get_number(item, ptr, "min_speed_rpm", API_OPTIONAL, API_NONNEG, &min_rpm, c->rep);
    int has_k = has_member(item, "k");
    int has_tab = has_member(item, "speed_table");
    if (has_member(item, "geometry")) {
        /* typed coefficients may stand beside a geometry; a request's "bearings" picks one */
        core_bearing_geom *g = &c->unit->geoms[b - c->unit->bearings];
        if (api_bearing_geom_parse(item, ptr, c->unit->u.rated_speed, got_min, min_rpm, g, c->rep))
            b->geometry = g;
        if (!has_k && !has_tab) {
            if (has_member(item, "c"))
                api_json_error(c->rep, ptr, "c", "needs k beside a geometry (else it is computed)");
            if (has_member(item, "m"))
                api_json_error(c->rep, ptr, "m", "needs k beside a geometry (else it is computed)");
            return;
        }
    }
    c->unit->typed[b - c->unit->bearings] = (unsigned char)(has_k || has_tab);
    if (has_k && has_tab)
        api_json_error(c->rep, ptr, "speed_table", "give either k or speed_table, not both");
    if (has_k) {
        get_matrix(c, item, ptr, "k", b->coef.k, 1);
        get_matrix(c, item, ptr, "c", b->coef.c, 1);
        get_matrix(c, item, ptr, "m", b->coef.m, 0);
        return;
    }
    if (has_tab) {
        if (has_member(item, "c"))
            api_json_error(c->rep, ptr, "c", "not allowed with speed_table (give c in its rows)");
        if (has_member(item, "m"))
            api_json_error(c->rep, ptr, "m", "not allowed with speed_table (give m in its rows)");
        const cJSON *arr = NULL;
        size_t n = 0;
        if (api_json_get_array(item, ptr, "speed_table", API_REQUIRED, API_MAX_SPEED_TABLE, &arr,
                               &n, c->rep) != API_GOT_OK)
            return;
        char tp[API_PTR_MAX];
        api_ptr_key(tp, ptr, "speed_table");
        if (n == 0) {
            api_json_error(c->rep, tp, NULL, "must have at least one row");
            return;
        }
        *table = core_calloc(n, sizeof **table);
        if (!*table) {
            c->oom = 1;
            return;
        }
        b->table = *table;
        b->n_table = n;
        parse_table(c, arr, n, tp, *table);
        return;
    }
    api_json_error(c->rep, ptr, "k", "is required (or give speed_table or geometry)");
}

/* rigid_bodies or bearings: an optional array of objects. */
static void parse_components(pctx *c, const cJSON *root, const char *key)
{
    int bearings = strcmp(key, "bearings") == 0;
    size_t cap = bearings ? API_MAX_BEARINGS : API_MAX_BODIES;
    const cJSON *arr = NULL;
    size_t n = 0;
    if (api_json_get_array(root, "", key, API_OPTIONAL, cap, &arr, &n, c->rep) != API_GOT_OK ||
        n == 0)
        return;
    api_unit *u = c->unit;
    if (bearings) {
        u->bearings = core_calloc(n, sizeof *u->bearings);
        if (!u->bearings) {
            c->oom = 1;
            return;
        }
        u->u.bearings = u->bearings;
        u->u.n_bearings = n;
    } else {
        u->bodies = core_calloc(n, sizeof *u->bodies);
        if (!u->bodies) {
            c->oom = 1;
            return;
        }
        u->u.bodies = u->bodies;
        u->u.n_bodies = n;
    }
    char base[API_PTR_MAX];
    api_ptr_key(base, "", key);
    size_t i = 0;
    for (const cJSON *item = arr->child; item && !c->oom; item = item->next, i++) {
        char ip[API_PTR_MAX];
        api_ptr_index(ip, base, i);
        if (bearings)
            parse_bearing(c, item, ip, &u->bearings[i], &u->tables[i]);
        else
            parse_body(c, item, ip, &u->bodies[i]);
    }
}

/* Names refer to components in requests and results: two of the same name are an error. */
static void check_names(pctx *c)
{
    const core_unit *u = &c->unit->u;
    size_t n = u->n_bodies + u->n_bearings;
    for (size_t i = 0; i < n; i++) {
        const char *ni = i < u->n_bodies ? u->bodies[i].name : u->bearings[i - u->n_bodies].name;
        if (!ni[0])
            continue;
        for (size_t j = 0; j < i; j++) {
            const char *nj =
                j < u->n_bodies ? u->bodies[j].name : u->bearings[j - u->n_bodies].name;
            if (strcmp(ni, nj) != 0)
                continue;
            char pi[API_PTR_MAX], pj[API_PTR_MAX];
            if (i < u->n_bodies)
                api_ptr_index(pi, "/rigid_bodies", i);
            else
                api_ptr_index(pi, "/bearings", i - u->n_bodies);
            if (j < u->n_bodies)
                api_ptr_index(pj, "/rigid_bodies", j);
            else
                api_ptr_index(pj, "/bearings", j - u->n_bodies);
            api_json_error(c->rep, pi, "name", "duplicate component name '%s' (also %s)", ni, pj);
            break;
        }
    }
}

/* ---- generator, turbine, damping ---------------------------------------------------- */

static void parse_pull(pctx *c, const cJSON *mp, core_generator *g, api_got got_h, api_got got_gap)
{
    static const char *const allowed[] = {
        "model",      "k_radial", "k_tangential", "stator_bore_radius", "linear_current_density",
        "pole_pairs", "law"};
    const char *ptr = "/generator/magnetic_pull";
    api_json_check_members(mp, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    const char *s = NULL;
    if (api_json_get_string(mp, ptr, "model", API_REQUIRED, 0, &s, c->rep) == API_GOT_OK) {
        if (strcmp(s, "none") == 0)
            g->model = CORE_UMP_NONE;
        else if (strcmp(s, "linear") == 0)
            g->model = CORE_UMP_LINEAR;
        else if (strcmp(s, "nonlinear") == 0)
            g->model = CORE_UMP_NONLINEAR;
        else
            api_json_error(c->rep, ptr, "model",
                           "must be 'none', 'linear' or 'nonlinear' (got '%.60s')", s);
    }
    if (api_json_get_string(mp, ptr, "law", API_OPTIONAL, 0, &s, c->rep) == API_GOT_OK) {
        if (strcmp(s, "radial") == 0)
            g->law = CORE_UMP_RADIAL;
        else if (strcmp(s, "componentwise") == 0)
            g->law = CORE_UMP_COMPONENTWISE;
        else
            api_json_error(c->rep, ptr, "law", "must be 'radial' or 'componentwise' (got '%.60s')",
                           s);
    }
    double kr = 0, rs = 0, ss = 0;
    long p = 0;
    api_got got_kr =
        api_json_get_number(mp, ptr, "k_radial", API_OPTIONAL, API_NONNEG, &kr, c->rep);
    api_json_get_number(mp, ptr, "k_tangential", API_OPTIONAL, API_ANY, &g->k_tangential, c->rep);
    api_got got_rs =
        api_json_get_number(mp, ptr, "stator_bore_radius", API_OPTIONAL, API_POSITIVE, &rs, c->rep);
    api_got got_ss = api_json_get_number(mp, ptr, "linear_current_density", API_OPTIONAL,
                                         API_POSITIVE, &ss, c->rep);
    api_got got_p = api_json_get_integer(mp, ptr, "pole_pairs", API_OPTIONAL, 1, 10000, &p, c->rep);
    int machine = got_rs != API_GOT_ABSENT || got_ss != API_GOT_ABSENT || got_p != API_GOT_ABSENT;
    if (got_kr == API_GOT_OK)
        g->k_radial = kr;
    if (machine && got_kr != API_GOT_ABSENT) {
        api_json_error(c->rep, ptr, NULL,
                       "give either k_radial or the machine data (stator_bore_radius, "
                       "linear_current_density, pole_pairs), not both");
        return;
    }
    if (machine) {
        static const char *const need[] = {"stator_bore_radius", "linear_current_density",
                                           "pole_pairs"};
        for (size_t i = 0; i < 3; i++)
            if (!has_member(mp, need[i]))
                api_json_error(c->rep, ptr, need[i], "is required with machine data");
        if (got_h == API_GOT_OK && g->rim_height == 0)
            api_json_error(c->rep, "/generator", "rim_height",
                           "must be > 0 when the magnetic pull is computed from machine data "
                           "(ke is proportional to the rim height)");
        if (got_rs == API_GOT_OK && got_ss == API_GOT_OK && got_p == API_GOT_OK &&
            got_h == API_GOT_OK && got_gap == API_GOT_OK && g->rim_height > 0) {
            /* ke = mu0 pi Ss^2 Rs^3 h / (2 p^2 dR^3) (MODEL §5, T 10) */
            g->k_radial = core_ump_ke(ss, rs, g->rim_height, (double)p, g->air_gap);
        }
        return;
    }
    if (g->model != CORE_UMP_NONE && got_kr == API_GOT_ABSENT)
        api_json_error(c->rep, ptr, "k_radial",
                       "is required (or give stator_bore_radius, linear_current_density and "
                       "pole_pairs)");
}

/* The generator and the turbine may carry a display name (docs/API.md: every component has an
 * optional name); results refer to them as "generator" and "turbine", so it is only checked. */
static void check_label(pctx *c, const cJSON *obj, const char *ptr)
{
    const char *name = NULL;
    (void)api_json_get_string(obj, ptr, "name", API_OPTIONAL, CORE_NAME_MAX - 1, &name, c->rep);
}

static void parse_generator(pctx *c, const cJSON *obj)
{
    static const char *const allowed[] = {
        "name",    "hub_z",         "rim_height",         "rim_offset",
        "air_gap", "magnetic_pull", "stator_eccentricity"};
    static const char *const xy[] = {"x", "y"};
    const char *ptr = "/generator";
    core_generator *g = &c->unit->u.generator;
    c->unit->u.has_generator = 1;
    api_json_check_members(obj, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    check_label(c, obj, ptr);
    if (api_json_get_number(obj, ptr, "hub_z", API_REQUIRED, API_ANY, &g->hub_z, c->rep) ==
        API_GOT_OK)
        check_z(c, ptr, "hub_z", &g->hub_z, "the generator hub");
    api_got got_h = api_json_get_number(obj, ptr, "rim_height", API_OPTIONAL, API_NONNEG,
                                        &g->rim_height, c->rep);
    if (got_h == API_GOT_ABSENT)
        got_h = API_GOT_OK; /* default 0: a point pull */
    api_json_get_number(obj, ptr, "rim_offset", API_OPTIONAL, API_ANY, &g->rim_offset, c->rep);
    api_got got_gap =
        api_json_get_number(obj, ptr, "air_gap", API_REQUIRED, API_POSITIVE, &g->air_gap, c->rep);
    const cJSON *mp = NULL;
    if (api_json_get_object(obj, ptr, "magnetic_pull", API_OPTIONAL, &mp, c->rep) == API_GOT_OK)
        parse_pull(c, mp, g, got_h, got_gap);
    const cJSON *se = NULL;
    if (api_json_get_object(obj, ptr, "stator_eccentricity", API_OPTIONAL, &se, c->rep) ==
        API_GOT_OK) {
        const char *sp = "/generator/stator_eccentricity";
        api_json_check_members(se, sp, xy, 2, c->rep);
        api_got gx =
            api_json_get_number(se, sp, "x", API_OPTIONAL, API_ANY, &g->stator_ecc_x, c->rep);
        api_got gy =
            api_json_get_number(se, sp, "y", API_OPTIONAL, API_ANY, &g->stator_ecc_y, c->rep);
        double e = hypot(g->stator_ecc_x, g->stator_ecc_y);
        if (gx != API_GOT_BAD && gy != API_GOT_BAD && got_gap == API_GOT_OK && e >= g->air_gap)
            api_json_error(c->rep, sp, NULL,
                           "must be smaller than the air gap (|e| = %g m, air_gap %g m)", e,
                           g->air_gap);
    }
}

static void parse_turbine(pctx *c, const cJSON *obj)
{
    static const char *const allowed[] = {
        "name",          "z",     "radius", "clearance", "contact_stiffness", "friction",
        "lateral_force", "blades"};
    static const char *const xy[] = {"x", "y"};
    const char *ptr = "/turbine";
    core_turbine *t = &c->unit->u.turbine;
    c->unit->u.has_turbine = 1;
    api_json_check_members(obj, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    check_label(c, obj, ptr);
    if (api_json_get_number(obj, ptr, "z", API_REQUIRED, API_ANY, &t->z, c->rep) == API_GOT_OK)
        check_z(c, ptr, "z", &t->z, "the turbine");
    api_json_get_number(obj, ptr, "radius", API_REQUIRED, API_POSITIVE, &t->radius, c->rep);
    api_json_get_number(obj, ptr, "clearance", API_REQUIRED, API_POSITIVE, &t->clearance, c->rep);
    api_json_get_number(obj, ptr, "contact_stiffness", API_REQUIRED, API_NONNEG,
                        &t->contact_stiffness, c->rep);
    api_json_get_number(obj, ptr, "friction", API_OPTIONAL, API_NONNEG, &t->friction, c->rep);
    const cJSON *lf = NULL;
    if (api_json_get_object(obj, ptr, "lateral_force", API_OPTIONAL, &lf, c->rep) == API_GOT_OK) {
        const char *lp = "/turbine/lateral_force";
        api_json_check_members(lf, lp, xy, 2, c->rep);
        api_json_get_number(lf, lp, "x", API_OPTIONAL, API_ANY, &t->lateral_fx, c->rep);
        api_json_get_number(lf, lp, "y", API_OPTIONAL, API_ANY, &t->lateral_fy, c->rep);
    }
    long blades = 0;
    if (api_json_get_integer(obj, ptr, "blades", API_OPTIONAL, 1, API_MAX_BLADES, &blades,
                             c->rep) == API_GOT_OK)
        t->blades = (int)blades;
}

static void parse_damping(pctx *c, const cJSON *obj)
{
    static const char *const allowed[] = {"mass_proportional", "stiffness_proportional"};
    const char *ptr = "/damping";
    api_json_check_members(obj, ptr, allowed, 2, c->rep);
    api_json_get_number(obj, ptr, "mass_proportional", API_OPTIONAL, API_NONNEG,
                        &c->unit->u.damping_mass, c->rep);
    api_json_get_number(obj, ptr, "stiffness_proportional", API_OPTIONAL, API_NONNEG,
                        &c->unit->u.damping_stiffness, c->rep);
}

/* ---- the document ------------------------------------------------------------------- */

/* Design speeds (issue 17, docs/separation_margins.md): "operating_speed_range_rpm"
 * {"min", "max"} with 0 < min <= max holding the rated speed, and "runaway_speed_rpm" (the
 * speed the unit reaches with full gate and no load), at least the top of the operating
 * range and the rated speed. */
static void parse_design_speeds(pctx *c, const cJSON *root, double rated_rpm)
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

static void parse_root(pctx *c, const cJSON *root)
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
        copy_name(u->name, sizeof u->name, name);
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
    parse_components(c, root, "rigid_bodies");
    if (c->oom)
        return;
    parse_components(c, root, "bearings");
    if (c->oom)
        return;
    check_names(c);
    if (api_json_get_object(root, "", "generator", API_OPTIONAL, &obj, c->rep) == API_GOT_OK)
        parse_generator(c, obj);
    if (api_json_get_object(root, "", "turbine", API_OPTIONAL, &obj, c->rep) == API_GOT_OK)
        parse_turbine(c, obj);
    if (api_json_get_object(root, "", "damping", API_OPTIONAL, &obj, c->rep) == API_GOT_OK)
        parse_damping(c, obj);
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
    pctx *c = core_calloc(1, sizeof *c);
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
