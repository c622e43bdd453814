/* api/bearing_geom.c — a bearing's "geometry" JSON (docs/API.md "Bearings with geometry") ->
 * core_bearing_geom in SI, every field checked at its JSON Pointer. */
#include <math.h>
#include <string.h>

#include "api/bearing_int.h"
#include "api/json_check.h"
#include "api/units.h"

#define MAX_GROOVES 64 /* core/bearing_plain.c's limit */

/* A required positive length-like number; 1 when valid. */
static int need_pos(const cJSON *obj, const char *ptr, const char *key, double *v, api_report *rep)
{
    return api_json_get_number(obj, ptr, key, API_REQUIRED, API_POSITIVE, v, rep) == API_GOT_OK;
}

/* The clearance must leave a journal: 0 < c < D / 2. */
static int check_clearance(const char *ptr, int ok_d, int ok_c, double d, double c, api_report *rep)
{
    if (ok_d && ok_c && !(c < 0.5 * d)) {
        api_json_error(rep, ptr, "radial_clearance",
                       "must be less than diameter / 2 (%g m; got %g m)", 0.5 * d, c);
        return 0;
    }
    return ok_d && ok_c;
}

static int parse_grooves(const cJSON *geom, const char *gp, core_plain_geom *p, api_report *rep)
{
    static const char *const allowed[] = {"count", "arc_deg", "first_deg"};
    const cJSON *gr = NULL;
    api_got got = api_json_get_object(geom, gp, "grooves", API_OPTIONAL, &gr, rep);
    if (got != API_GOT_OK)
        return got == API_GOT_ABSENT;
    char ptr[API_PTR_MAX];
    api_ptr_key(ptr, gp, "grooves");
    int ok = api_json_check_members(gr, ptr, allowed, 3, rep) == 0;
    long count = 0;
    double arc = 0, first = 0;
    api_got gc = api_json_get_integer(gr, ptr, "count", API_REQUIRED, 1, MAX_GROOVES, &count, rep);
    api_got ga = api_json_get_number(gr, ptr, "arc_deg", API_REQUIRED, API_NONNEG, &arc, rep);
    api_got gf = api_json_get_number(gr, ptr, "first_deg", API_OPTIONAL, API_ANY, &first, rep);
    ok = ok && gc == API_GOT_OK && ga == API_GOT_OK && gf != API_GOT_BAD;
    if (gc == API_GOT_OK && ga == API_GOT_OK && !((double)count * arc < 360.0)) {
        api_json_error(
            rep, ptr, "arc_deg",
            "count x arc_deg must be below 360 (got %ld x %g): the grooves leave no land", count,
            arc);
        ok = 0;
    }
    if (p->model == CORE_PLAIN_SHORT) {
        api_json_error(rep, gp, "grooves",
                       "not supported by the short model (Ocvirk's closed form has no grooves); "
                       "use model 'finite'");
        ok = 0;
    }
    p->n_grooves = (size_t)count;
    p->groove_arc = api_deg_to_rad(arc);
    p->first_groove = api_deg_to_rad(first);
    return ok;
}

static int parse_plain(const cJSON *geom, const char *gp, core_bearing_geom *g, api_report *rep)
{
    static const char *const allowed[] = {
        "type", "model", "diameter", "length", "radial_clearance", "viscosity", "grooves", "load"};
    core_plain_geom *p = &g->plain;
    int ok =
        api_json_check_members(geom, gp, allowed, sizeof allowed / sizeof allowed[0], rep) == 0;
    const char *model = NULL;
    p->model = CORE_PLAIN_FINITE;
    api_got gm = api_json_get_string(geom, gp, "model", API_OPTIONAL, 0, &model, rep);
    if (gm == API_GOT_OK) {
        if (strcmp(model, "short") == 0) {
            p->model = CORE_PLAIN_SHORT;
        } else if (strcmp(model, "finite") != 0) {
            api_json_error(rep, gp, "model", "must be 'finite' or 'short' (got '%.60s')", model);
            ok = 0;
        }
    }
    ok = ok && gm != API_GOT_BAD;
    int od = need_pos(geom, gp, "diameter", &p->diameter, rep);
    int ol = need_pos(geom, gp, "length", &p->length, rep);
    int oc = need_pos(geom, gp, "radial_clearance", &p->clearance, rep);
    int ov = need_pos(geom, gp, "viscosity", &p->viscosity, rep);
    ok = check_clearance(gp, od, oc, p->diameter, p->clearance, rep) && ok && ol && ov;
    return parse_grooves(geom, gp, p, rep) && ok;
}

static int parse_tilt(const cJSON *geom, const char *gp, core_bearing_geom *g, api_report *rep)
{
    static const char *const allowed[] = {
        "type",        "diameter",     "length",  "radial_clearance", "pads",
        "pad_arc_deg", "pivot_offset", "preload", "first_pivot_deg",  "viscosity",
        "pad_inertia", "load"};
    core_tilt_geom *t = &g->tilt;
    int ok =
        api_json_check_members(geom, gp, allowed, sizeof allowed / sizeof allowed[0], rep) == 0;
    int od = need_pos(geom, gp, "diameter", &t->diameter, rep);
    int ol = need_pos(geom, gp, "length", &t->length, rep);
    int oc = need_pos(geom, gp, "radial_clearance", &t->clearance, rep);
    int ov = need_pos(geom, gp, "viscosity", &t->viscosity, rep);
    ok = check_clearance(gp, od, oc, t->diameter, t->clearance, rep) && ok && ol && ov;
    long pads = 0;
    api_got gpads =
        api_json_get_integer(geom, gp, "pads", API_REQUIRED, 1, CORE_TILT_MAX_PADS, &pads, rep);
    double arc = 0, alpha = 0, m = 0, first = 0;
    api_got garc =
        api_json_get_number(geom, gp, "pad_arc_deg", API_REQUIRED, API_POSITIVE, &arc, rep);
    ok = ok && gpads == API_GOT_OK && garc == API_GOT_OK;
    if (gpads == API_GOT_OK && garc == API_GOT_OK && !((double)pads * arc < 360.0)) {
        api_json_error(rep, gp, "pad_arc_deg",
                       "pads x pad_arc_deg must be below 360 (got %ld x %g): the pads overlap",
                       pads, arc);
        ok = 0;
    }
    if (api_json_get_number(geom, gp, "pivot_offset", API_REQUIRED, API_ANY, &alpha, rep) ==
        API_GOT_OK) {
        if (!(alpha > 0 && alpha < 1)) {
            api_json_error(rep, gp, "pivot_offset",
                           "must be in (0, 1), the pivot's fraction of the arc from the leading "
                           "edge (got %g)",
                           alpha);
            ok = 0;
        }
    } else {
        ok = 0;
    }
    if (api_json_get_number(geom, gp, "preload", API_REQUIRED, API_NONNEG, &m, rep) == API_GOT_OK) {
        if (!(m < 1)) {
            api_json_error(rep, gp, "preload", "must be in [0, 1) (got %g)", m);
            ok = 0;
        }
    } else {
        ok = 0;
    }
    ok = api_json_get_number(geom, gp, "first_pivot_deg", API_REQUIRED, API_ANY, &first, rep) ==
             API_GOT_OK &&
         ok;
    t->pad_inertia = 0;
    ok = api_json_get_number(geom, gp, "pad_inertia", API_OPTIONAL, API_NONNEG, &t->pad_inertia,
                             rep) != API_GOT_BAD &&
         ok;
    t->pads = (size_t)pads;
    t->pad_arc = api_deg_to_rad(arc);
    t->pivot_offset = alpha;
    t->preload = m;
    t->first_pivot = api_deg_to_rad(first);
    t->lock_pads = 0;
    return ok;
}

/* "load": {"from": "static", "min_force"?}: the load comes from the rotor's own static
 * solution (core/bearing_load.h); the load-law members are refused beside it. */
static int parse_load_from(const cJSON *ld, const char *ptr, core_bearing_geom *g, api_report *rep)
{
    static const char *const law[] = {"force", "direction_deg", "at_speed_rpm", "speed_exponent"};
    int ok = 1;
    for (size_t i = 0; i < sizeof law / sizeof law[0]; i++)
        if (cJSON_GetObjectItemCaseSensitive(ld, law[i])) {
            api_json_error(rep, ptr, law[i],
                           "is not allowed with \"from\": \"static\" (the load is the bearing's "
                           "reaction in the rotor's static solution)");
            ok = 0;
        }
    const char *from = NULL;
    if (api_json_get_string(ld, ptr, "from", API_REQUIRED, 0, &from, rep) != API_GOT_OK) {
        ok = 0;
    } else if (strcmp(from, "static") != 0) {
        api_json_error(rep, ptr, "from", "must be 'static' (got '%.60s')", from);
        ok = 0;
    }
    /* unknown members (the load-law ones are refused above) */
    static const char *const known[] = {"from",          "min_force",    "force",
                                        "direction_deg", "at_speed_rpm", "speed_exponent"};
    ok = api_json_check_members(ld, ptr, known, sizeof known / sizeof known[0], rep) == 0 && ok;
    g->load_from_static = 1;
    g->load_min_force = -1; /* the default rule of core/bearing_load.h */
    double mf = 0;
    api_got gm = api_json_get_number(ld, ptr, "min_force", API_OPTIONAL, API_NONNEG, &mf, rep);
    if (gm == API_GOT_OK)
        g->load_min_force = mf;
    ok = ok && gm != API_GOT_BAD;
    if (gm == API_GOT_OK && mf == 0 && g->kind == CORE_BEARING_KIND_PLAIN &&
        g->plain.model == CORE_PLAIN_SHORT) {
        api_json_error(rep, ptr, "min_force",
                       "must be > 0 for the short model (Ocvirk's closed form needs a load); "
                       "leave it out for the default, 1 %% of the largest static load");
        ok = 0;
    }
    return ok;
}

static int parse_load(const cJSON *geom, const char *gp, core_bearing_geom *g, api_report *rep)
{
    static const char *const allowed[] = {"force", "direction_deg", "at_speed_rpm",
                                          "speed_exponent"};
    const cJSON *ld = NULL;
    if (api_json_get_object(geom, gp, "load", API_REQUIRED, &ld, rep) != API_GOT_OK)
        return 0;
    char ptr[API_PTR_MAX];
    api_ptr_key(ptr, gp, "load");
    if (cJSON_GetObjectItemCaseSensitive(ld, "from"))
        return parse_load_from(ld, ptr, g, rep);
    if (cJSON_GetObjectItemCaseSensitive(ld, "min_force")) {
        api_json_error(rep, ptr, "min_force", "is only allowed with \"from\": \"static\"");
        return 0;
    }
    int ok = api_json_check_members(ld, ptr, allowed, 4, rep) == 0;
    double dir = 0, ref = 0, ex = 0;
    api_got gf =
        api_json_get_number(ld, ptr, "force", API_REQUIRED, API_NONNEG, &g->load_force, rep);
    api_got gd = api_json_get_number(ld, ptr, "direction_deg", API_REQUIRED, API_ANY, &dir, rep);
    api_got gr =
        api_json_get_number(ld, ptr, "at_speed_rpm", API_OPTIONAL, API_POSITIVE, &ref, rep);
    api_got ge = api_json_get_number(ld, ptr, "speed_exponent", API_OPTIONAL, API_ANY, &ex, rep);
    ok = ok && gf == API_GOT_OK && gd == API_GOT_OK && gr != API_GOT_BAD && ge != API_GOT_BAD;
    if (ge == API_GOT_OK && ex != 0 && gr == API_GOT_ABSENT) {
        api_json_error(rep, ptr, "at_speed_rpm",
                       "is required when speed_exponent is not 0 (the load is force at "
                       "at_speed_rpm, scaled by (speed / at_speed_rpm)^%g)",
                       ex);
        ok = 0;
    }
    if (gf == API_GOT_OK && g->load_force == 0 && g->kind == CORE_BEARING_KIND_PLAIN &&
        g->plain.model == CORE_PLAIN_SHORT) {
        api_json_error(rep, ptr, "force",
                       "must be > 0 for the short model (Ocvirk's closed form needs a load; use "
                       "model 'finite' for an unloaded bearing)");
        ok = 0;
    }
    g->load_direction = api_deg_to_rad(dir);
    g->load_ref_speed = gr == API_GOT_OK ? api_rpm_to_rad_s(ref) : 0;
    g->load_exponent = ge == API_GOT_OK ? ex : 0;
    return ok;
}

int api_bearing_geom_parse(const cJSON *item,
                           const char *ptr,
                           double rated_speed,
                           int got_min,
                           double min_rpm,
                           core_bearing_geom *out,
                           api_report *rep)
{
    memset(out, 0, sizeof *out);
    const cJSON *geom = NULL;
    if (api_json_get_object(item, ptr, "geometry", API_REQUIRED, &geom, rep) != API_GOT_OK)
        return 0;
    char gp[API_PTR_MAX];
    api_ptr_key(gp, ptr, "geometry");
    int ok = 1;
    if (got_min == API_GOT_OK) {
        if (!(min_rpm > 0)) {
            api_json_error(rep, ptr, "min_speed_rpm",
                           "must be > 0 for a fluid-film bearing (a film has no stiffness at "
                           "standstill; got %g)",
                           min_rpm);
            ok = 0;
        }
        out->min_speed = api_rpm_to_rad_s(min_rpm);
    } else {
        /* docs/API.md: default 5 % of rated_speed_rpm, else 1 rpm */
        out->min_speed = rated_speed > 0 ? 0.05 * rated_speed : api_rpm_to_rad_s(1.0);
    }
    const char *type = NULL;
    if (api_json_get_string(geom, gp, "type", API_REQUIRED, 0, &type, rep) != API_GOT_OK)
        return 0;
    if (strcmp(type, "plain") == 0) {
        out->kind = CORE_BEARING_KIND_PLAIN;
        ok = parse_plain(geom, gp, out, rep) && ok;
    } else if (strcmp(type, "tilting_pad") == 0) {
        out->kind = CORE_BEARING_KIND_TILT;
        ok = parse_tilt(geom, gp, out, rep) && ok;
    } else {
        api_json_error(rep, gp, "type", "must be 'plain' or 'tilting_pad' (got '%.60s')", type);
        return 0;
    }
    return parse_load(geom, gp, out, rep) && ok;
}
