/* api/unit_components.c — the unit's "rigid_bodies" and "bearings" (docs/API.md "Unit
 * definition"): bodies with their unbalance, bearings with constant coefficients, a speed table,
 * a geometry (api/bearing_geom.c) or a support (api/bearing_support.c), and the names they
 * share; read by api/unit.c's document parse (api/unit_int.h). */
#include "api/unit.h"
#include "api/unit_int.h"

#include <string.h>

#include <cjson/cJSON.h>

#include "api/bearing_int.h"
#include "api/json_check.h"
#include "api/support_int.h"
#include "api/units.h"
#include "core/mem.h"

static void parse_name(api_unit_ctx *c, const cJSON *item, const char *ptr, char *dst)
{
    const char *name = NULL;
    if (api_json_get_string(item, ptr, "name", API_OPTIONAL, CORE_NAME_MAX - 1, &name, c->rep) ==
        API_GOT_OK)
        api_unit_copy_name(dst, CORE_NAME_MAX, name);
}

static void parse_body(api_unit_ctx *c, const cJSON *item, const char *ptr, core_rigid_body *b)
{
    static const char *const allowed[] = {"name", "z", "mass", "Jp", "Jt", "unbalance"};
    static const char *const unb_allowed[] = {"eccentricity", "phase_deg"};
    if (!api_unit_want_object(c, item, ptr))
        return;
    api_json_check_members(item, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    parse_name(c, item, ptr, b->name);
    char who[CORE_NAME_MAX + API_PTR_MAX + 16];
    api_unit_label(who, sizeof who, "rigid body", b->name, ptr);
    if (api_json_get_number(item, ptr, "z", API_REQUIRED, API_ANY, &b->z, c->rep) == API_GOT_OK)
        api_unit_check_z(c, ptr, "z", &b->z, who);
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
parse_table(api_unit_ctx *c, const cJSON *arr, size_t n, const char *ptr, core_bearing_coef *rows)
{
    static const char *const allowed[] = {"speed_rpm", "k", "c", "m"};
    double prev = 0;
    int have_prev = 0;
    size_t i = 0;
    for (const cJSON *item = arr->child; item && i < n; item = item->next, i++) {
        char rp[API_PTR_MAX];
        api_ptr_index(rp, ptr, i);
        have_prev = have_prev && i > 0;
        if (!api_unit_want_object(c, item, rp)) {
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
        api_unit_get_matrix(c, item, rp, "k", rows[i].k, 1);
        api_unit_get_matrix(c, item, rp, "c", rows[i].c, 1);
        api_unit_get_matrix(c, item, rp, "m", rows[i].m, 0);
    }
}

static void parse_bearing(
    api_unit_ctx *c, const cJSON *item, const char *ptr, core_bearing *b, core_bearing_coef **table)
{
    static const char *const allowed[] = {
        "name", "z", "k", "c", "m", "speed_table", "geometry", "min_speed_rpm", "support"};
    if (!api_unit_want_object(c, item, ptr))
        return;
    api_json_check_members(item, ptr, allowed, sizeof allowed / sizeof allowed[0], c->rep);
    parse_name(c, item, ptr, b->name);
    char who[CORE_NAME_MAX + API_PTR_MAX + 16];
    api_unit_label(who, sizeof who, "bearing", b->name, ptr);
    if (api_json_get_number(item, ptr, "z", API_REQUIRED, API_ANY, &b->z, c->rep) == API_GOT_OK)
        api_unit_check_z(c, ptr, "z", &b->z, who);
    /* issue 6: a support between the bearing and ground, whatever gives the coefficients */
    api_bearing_support_parse(item, ptr, b, c->rep);
    double min_rpm = 0; /* a field of fluid-film bearings (docs/API.md) */
    api_got got_min =
        api_json_get_number(item, ptr, "min_speed_rpm", API_OPTIONAL, API_NONNEG, &min_rpm, c->rep);
    int has_k = api_unit_has_member(item, "k");
    int has_tab = api_unit_has_member(item, "speed_table");
    if (api_unit_has_member(item, "geometry")) {
        /* typed coefficients may stand beside a geometry; a request's "bearings" picks one */
        core_bearing_geom *g = &c->unit->geoms[b - c->unit->bearings];
        if (api_bearing_geom_parse(item, ptr, c->unit->u.rated_speed, got_min, min_rpm, g, c->rep))
            b->geometry = g;
        if (!has_k && !has_tab) {
            if (api_unit_has_member(item, "c"))
                api_json_error(c->rep, ptr, "c", "needs k beside a geometry (else it is computed)");
            if (api_unit_has_member(item, "m"))
                api_json_error(c->rep, ptr, "m", "needs k beside a geometry (else it is computed)");
            return;
        }
    }
    c->unit->typed[b - c->unit->bearings] = (unsigned char)(has_k || has_tab);
    if (has_k && has_tab)
        api_json_error(c->rep, ptr, "speed_table", "give either k or speed_table, not both");
    if (has_k) {
        api_unit_get_matrix(c, item, ptr, "k", b->coef.k, 1);
        api_unit_get_matrix(c, item, ptr, "c", b->coef.c, 1);
        api_unit_get_matrix(c, item, ptr, "m", b->coef.m, 0);
        return;
    }
    if (has_tab) {
        if (api_unit_has_member(item, "c"))
            api_json_error(c->rep, ptr, "c", "not allowed with speed_table (give c in its rows)");
        if (api_unit_has_member(item, "m"))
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
void api_unit_parse_components(api_unit_ctx *c, const cJSON *root, const char *key)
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
void api_unit_check_names(api_unit_ctx *c)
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
