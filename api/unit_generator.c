/* api/unit_generator.c — the unit's "generator" (its unbalanced magnetic pull, MODEL §5),
 * "turbine" and "damping" (docs/API.md "Unit definition"); read by api/unit.c's document parse
 * (api/unit_int.h). */
#include "api/unit.h"
#include "api/unit_int.h"

#include <math.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/json_check.h"
#include "core/ump.h"

static void
parse_pull(api_unit_ctx *c, const cJSON *mp, core_generator *g, api_got got_h, api_got got_gap)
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
            if (!api_unit_has_member(mp, need[i]))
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
static void check_label(api_unit_ctx *c, const cJSON *obj, const char *ptr)
{
    const char *name = NULL;
    (void)api_json_get_string(obj, ptr, "name", API_OPTIONAL, CORE_NAME_MAX - 1, &name, c->rep);
}

void api_unit_parse_generator(api_unit_ctx *c, const cJSON *obj)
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
        api_unit_check_z(c, ptr, "hub_z", &g->hub_z, "the generator hub");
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

void api_unit_parse_turbine(api_unit_ctx *c, const cJSON *obj)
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
        api_unit_check_z(c, ptr, "z", &t->z, "the turbine");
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

void api_unit_parse_damping(api_unit_ctx *c, const cJSON *obj)
{
    static const char *const allowed[] = {"mass_proportional", "stiffness_proportional"};
    const char *ptr = "/damping";
    api_json_check_members(obj, ptr, allowed, 2, c->rep);
    api_json_get_number(obj, ptr, "mass_proportional", API_OPTIONAL, API_NONNEG,
                        &c->unit->u.damping_mass, c->rep);
    api_json_get_number(obj, ptr, "stiffness_proportional", API_OPTIONAL, API_NONNEG,
                        &c->unit->u.damping_stiffness, c->rep);
}
