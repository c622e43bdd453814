/* tests/api/test_bearing_geom.c — the "geometry" of a bearing in the unit JSON
 * (api/bearing_geom.c, docs/API.md "Bearings with geometry"): SI values, defaults, every refusal
 * at its JSON Pointer. */
#include <math.h>
#include <string.h>

#include "api/unit.h"
#include "core/bearing_geom.h"
#include "tests/t.h"

#define BG_PI 3.14159265358979323846
#define BG_BASE                                                                                    \
    "\"materials\":{\"steel\":{\"E\":2.1e11,\"nu\":0.29,\"rho\":7810}},\"shaft\":"                 \
    "{\"sections\":[{\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"steel\"}]}"
#define BG_PLAIN                                                                                   \
    "\"type\":\"plain\",\"diameter\":0.62,\"length\":0.31,\"radial_clearance\":3.1e-4,"            \
    "\"viscosity\":0.0285"
#define BG_LOAD "\"load\":{\"force\":30000,\"direction_deg\":-90}"
#define BG_TILT                                                                                    \
    "\"type\":\"tilting_pad\",\"diameter\":1.1,\"length\":0.3,\"radial_clearance\":3.3e-4,"        \
    "\"pads\":12,\"pad_arc_deg\":26,\"pivot_offset\":0.6,\"preload\":0.15,\"first_pivot_deg\":15," \
    "\"viscosity\":0.0317"
#define BG_UNIT(rated, brg) "{" rated BG_BASE ",\"bearings\":[{\"name\":\"g\",\"z\":0.35," brg "}]}"

static api_unit *bg_ok(const char *text, int line)
{
    api_report rep;
    api_unit *u = NULL;
    if (api_unit_parse(text, strlen(text), &u, &rep) != CORE_OK || !u)
        t_fail(__FILE__, line, "bg_ok", "first error %s '%s'", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    return u;
}

static void bg_err(const char *text, const char *ptr, const char *substr, int line)
{
    api_report rep;
    api_unit *u = NULL;
    core_code rc = api_unit_parse(text, strlen(text), &u, &rep);
    int hit = 0;
    for (size_t i = 0; i < rep.n; i++)
        hit |= strcmp(rep.errors[i].where, ptr) == 0 && strstr(rep.errors[i].detail, substr);
    if (rc != API_E_SCHEMA || u || !hit)
        t_fail(__FILE__, line, "bg_err", "want %s '%s'; got rc %d, %zu errors, first %s '%s'", ptr,
               substr, (int)rc, rep.n, rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    api_unit_destroy(u);
}

#define BG_ERR(brg, ptr, substr) bg_err(BG_UNIT("", brg), ptr, substr, __LINE__)

T_TEST(bearinggeom_plain_si)
{
    api_unit *u = bg_ok(BG_UNIT("\"rated_speed_rpm\":150,",
                                "\"geometry\":{" BG_PLAIN ",\"model\":\"finite\",\"grooves\":{"
                                "\"count\":2,\"arc_deg\":20,\"first_deg\":90},\"load\":{\"force\":"
                                "30000,\"direction_deg\":247.5,\"at_speed_rpm\":150,"
                                "\"speed_exponent\":2}}"),
                        __LINE__);
    const core_unit *cu = api_unit_core(u);
    const core_bearing_geom *g = cu ? cu->bearings[0].geometry : NULL;
    T_CHECK(g != NULL);
    if (g) {
        T_CHECK_EQ(g->kind, CORE_BEARING_KIND_PLAIN);
        T_CHECK_EQ(g->plain.model, CORE_PLAIN_FINITE);
        T_CHECK_REL(g->plain.diameter, 0.62, 0);
        T_CHECK_REL(g->plain.clearance, 3.1e-4, 0);
        T_CHECK_EQ(g->plain.n_grooves, 2);
        T_CHECK_REL(g->plain.groove_arc, 20 * BG_PI / 180, 1e-15);
        T_CHECK_REL(g->plain.first_groove, BG_PI / 2, 1e-15);
        T_CHECK_REL(g->load_direction, 247.5 * BG_PI / 180, 1e-15);
        T_CHECK_REL(g->load_ref_speed, 150 * BG_PI / 30, 1e-15);
        T_CHECK_REL(g->load_exponent, 2, 0);
        /* min_speed_rpm default: 5 % of rated 150 rpm = 7.5 rpm */
        T_CHECK_REL(g->min_speed, 7.5 * BG_PI / 30, 1e-14);
        /* F = 30 kN (75 / 150)^2 at 75 rpm along 247.5 deg */
        double l[2];
        core_bearing_geom_load(g, 75 * BG_PI / 30, l);
        T_CHECK_REL(l[0], 7500 * cos(247.5 * BG_PI / 180), 1e-12);
        T_CHECK_REL(l[1], 7500 * sin(247.5 * BG_PI / 180), 1e-12);
    }
    api_unit_destroy(u);
    /* model defaults to finite; no rated speed: min speed 1 rpm; exponent 0 needs no ref */
    u = bg_ok(BG_UNIT("", "\"geometry\":{" BG_PLAIN "," BG_LOAD "}"), __LINE__);
    cu = api_unit_core(u);
    g = cu ? cu->bearings[0].geometry : NULL;
    T_CHECK(g && g->plain.model == CORE_PLAIN_FINITE && g->plain.n_grooves == 0);
    T_CHECK(g && fabs(g->min_speed - BG_PI / 30) < 1e-15 && g->load_exponent == 0);
    api_unit_destroy(u);
    /* explicit min_speed_rpm wins */
    u = bg_ok(BG_UNIT("\"rated_speed_rpm\":150,",
                      "\"min_speed_rpm\":12.5,\"geometry\":{" BG_PLAIN "," BG_LOAD "}"),
              __LINE__);
    cu = api_unit_core(u);
    T_CHECK(cu && fabs(cu->bearings[0].geometry->min_speed - 12.5 * BG_PI / 30) < 1e-14);
    T_CHECK(cu && cu->bearings[0].n_table == 0);
    api_unit_destroy(u);
}

T_TEST(bearinggeom_tilting_pad_si)
{
    api_unit *u =
        bg_ok(BG_UNIT("", "\"geometry\":{" BG_TILT ",\"pad_inertia\":0.73," BG_LOAD "}"), __LINE__);
    const core_unit *cu = api_unit_core(u);
    const core_bearing_geom *g = cu ? cu->bearings[0].geometry : NULL;
    T_CHECK(g != NULL);
    if (g) {
        T_CHECK_EQ(g->kind, CORE_BEARING_KIND_TILT);
        T_CHECK_EQ(g->tilt.pads, 12);
        T_CHECK_REL(g->tilt.pad_arc, 26 * BG_PI / 180, 1e-15);
        T_CHECK_REL(g->tilt.pivot_offset, 0.6, 0);
        T_CHECK_REL(g->tilt.preload, 0.15, 0);
        T_CHECK_REL(g->tilt.first_pivot, 15 * BG_PI / 180, 1e-15);
        T_CHECK_REL(g->tilt.pad_inertia, 0.73, 0);
        T_CHECK_REL(g->load_direction, -BG_PI / 2, 1e-15);
    }
    api_unit_destroy(u);
}

T_TEST(bearinggeom_refusals)
{
    /* at_speed_rpm is needed when the load scales with speed */
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"load\":{\"force\":3e4,\"direction_deg\":0,"
           "\"speed_exponent\":2}}",
           "/bearings/0/geometry/load/at_speed_rpm", "is required when speed_exponent");
    BG_ERR("\"geometry\":{" BG_PLAIN "}", "/bearings/0/geometry/load", "is required");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"load\":{\"force\":-1,\"direction_deg\":0}}",
           "/bearings/0/geometry/load/force", ">= 0");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"load\":{\"force\":1,\"direction_deg\":0,\"at_speed_rpm\":"
           "0,\"speed_exponent\":2}}",
           "/bearings/0/geometry/load/at_speed_rpm", "> 0");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"load\":{\"force\":1,\"angle\":0}}",
           "/bearings/0/geometry/load/angle", "unknown member");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"model\":\"short\",\"load\":{\"force\":0,"
           "\"direction_deg\":0}}",
           "/bearings/0/geometry/load/force", "short model");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"model\":\"long\"," BG_LOAD "}",
           "/bearings/0/geometry/model", "'finite' or 'short'");
    BG_ERR("\"geometry\":{\"type\":\"foil\"," BG_LOAD "}", "/bearings/0/geometry/type",
           "'plain' or 'tilting_pad'");
    BG_ERR("\"geometry\":{\"type\":\"plain\",\"diameter\":0.62,\"length\":0.31,"
           "\"radial_clearance\":0.31,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/radial_clearance", "diameter / 2");
    BG_ERR("\"geometry\":{\"type\":\"plain\",\"diameter\":0.62,\"length\":0,"
           "\"radial_clearance\":3e-4,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/length", "> 0");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"colour\":1," BG_LOAD "}", "/bearings/0/geometry/colour",
           "unknown member");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"grooves\":{\"count\":4,\"arc_deg\":95}," BG_LOAD "}",
           "/bearings/0/geometry/grooves/arc_deg", "below 360");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"grooves\":{\"count\":0,\"arc_deg\":5}," BG_LOAD "}",
           "/bearings/0/geometry/grooves/count", "");
    BG_ERR("\"geometry\":{" BG_PLAIN ",\"model\":\"short\",\"grooves\":{\"count\":2,\"arc_deg\":"
           "20}," BG_LOAD "}",
           "/bearings/0/geometry/grooves", "short model");
    BG_ERR("\"geometry\":3", "/bearings/0/geometry", "object");
    BG_ERR("\"min_speed_rpm\":0,\"geometry\":{" BG_PLAIN "," BG_LOAD "}",
           "/bearings/0/min_speed_rpm", "> 0");
    BG_ERR("\"k\":[[1,0],[0,1]],\"speed_table\":[],\"geometry\":{" BG_PLAIN "," BG_LOAD "}",
           "/bearings/0/speed_table", "not both");
    BG_ERR("\"c\":[[1,0],[0,1]],\"geometry\":{" BG_PLAIN "," BG_LOAD "}", "/bearings/0/c",
           "computed");
    BG_ERR("\"m\":[[1,0],[0,1]],\"geometry\":{" BG_PLAIN "," BG_LOAD "}", "/bearings/0/m",
           "computed");
    /* tilting pads */
    BG_ERR("\"geometry\":{\"type\":\"tilting_pad\",\"diameter\":1.1,\"length\":0.3,"
           "\"radial_clearance\":3.3e-4,\"pads\":14,\"pad_arc_deg\":26,\"pivot_offset\":0.6,"
           "\"preload\":0.15,\"first_pivot_deg\":15,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/pad_arc_deg", "overlap");
    BG_ERR("\"geometry\":{\"type\":\"tilting_pad\",\"diameter\":1.1,\"length\":0.3,"
           "\"radial_clearance\":3.3e-4,\"pads\":0,\"pad_arc_deg\":26,\"pivot_offset\":0.6,"
           "\"preload\":0.15,\"first_pivot_deg\":15,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/pads", "");
    BG_ERR("\"geometry\":{\"type\":\"tilting_pad\",\"diameter\":1.1,\"length\":0.3,"
           "\"radial_clearance\":3.3e-4,\"pads\":12,\"pad_arc_deg\":26,\"pivot_offset\":1.0,"
           "\"preload\":0.15,\"first_pivot_deg\":15,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/pivot_offset", "(0, 1)");
    BG_ERR("\"geometry\":{\"type\":\"tilting_pad\",\"diameter\":1.1,\"length\":0.3,"
           "\"radial_clearance\":3.3e-4,\"pads\":12,\"pad_arc_deg\":26,\"pivot_offset\":0.6,"
           "\"preload\":1,\"first_pivot_deg\":15,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/preload", "[0, 1)");
    BG_ERR("\"geometry\":{\"type\":\"tilting_pad\",\"diameter\":1.1,\"length\":0.3,"
           "\"radial_clearance\":3.3e-4,\"pads\":12,\"pad_arc_deg\":26,\"pivot_offset\":0.6,"
           "\"preload\":0.1,\"viscosity\":0.03," BG_LOAD "}",
           "/bearings/0/geometry/first_pivot_deg", "is required");
    BG_ERR("\"geometry\":{" BG_TILT ",\"pad_inertia\":-2," BG_LOAD "}",
           "/bearings/0/geometry/pad_inertia", ">= 0");
    BG_ERR("\"geometry\":{" BG_TILT ",\"model\":\"short\"," BG_LOAD "}",
           "/bearings/0/geometry/model", "unknown member");
}

T_TEST(bearinggeom_eval_errors)
{
    /* core_bearing_eval refuses a geometry with no min speed or a bad load law */
    core_bearing_geom g;
    memset(&g, 0, sizeof g);
    g.kind = CORE_BEARING_KIND_PLAIN;
    g.plain = (core_plain_geom){CORE_PLAIN_SHORT, 0.1, 0.03, 1e-4, 0.1, 0, 0, 0};
    g.load_force = 525;
    core_err err;
    core_err_clear(&err);
    T_CHECK(core_bearing_eval_create(&g, NULL, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    g.min_speed = 2.5;
    g.load_exponent = 2;
    T_CHECK(core_bearing_eval_create(&g, NULL, NULL) == NULL);
    g.load_exponent = 0;
    g.kind = (core_bearing_kind)7;
    T_CHECK(core_bearing_eval_create(&g, NULL, NULL) == NULL);
    g.kind = CORE_BEARING_KIND_PLAIN;
    g.plain.clearance = 0.2; /* beyond the radius: the plain solver refuses */
    T_CHECK(core_bearing_eval_create(&g, NULL, NULL) == NULL);
    g.plain.clearance = 1e-4;
    core_bearing_eval *ev = core_bearing_eval_create(&g, NULL, NULL);
    T_CHECK(ev != NULL);
    core_bearing_result r;
    int clamped = -1;
    T_CHECK_EQ(core_bearing_eval_pressure(ev, 0, NULL, 0, NULL, NULL, NULL, NULL, NULL),
               CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_solve(ev, NAN, 0, &r, &clamped, NULL), CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_solve(ev, -1, 0, &r, &clamped, NULL), CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_solve(ev, 0, 0, &r, &clamped, NULL), CORE_OK);
    T_CHECK_EQ(clamped, 1);
    T_CHECK_REL(r.omega, 2.5, 0);
    T_CHECK_EQ(core_bearing_eval_solve(ev, 3.75, 0, &r, &clamped, NULL), CORE_OK);
    T_CHECK_EQ(clamped, 0);
    T_CHECK_EQ(core_bearing_eval_n_films(ev), 1);
    size_t nt = 0, nz = 0;
    T_CHECK_EQ(core_bearing_eval_pressure(ev, 1, NULL, 0, &nt, &nz, NULL, NULL, NULL),
               CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_pressure(ev, 0, NULL, 0, &nt, &nz, NULL, NULL, NULL), CORE_OK);
    double p[2];
    T_CHECK_EQ(core_bearing_eval_pressure(ev, 0, p, 1, NULL, NULL, NULL, NULL, NULL), CORE_E_DIM);
    core_bearing_eval_destroy(ev);
    core_bearing_eval_destroy(NULL);
    T_CHECK_EQ(core_bearing_eval_solve(NULL, 1, 0, &r, NULL, NULL), CORE_E_INVALID);
}
