/* tests/core/test_bearing_load.c — guide-bearing loads from the rotor's stationary point
 * (core/bearing_load.c).
 *
 * Independent checks: (1) two bearings are statically determinate: whatever their stiffness,
 * the reactions to a lateral force F at z_t are the lever rule F (z_t - z1) / (z2 - z1) at
 * bearing 2 and F - that at bearing 1 (statics), and the coefficients equal those of a bearing
 * given that load by its load law; (2) three bearings: the converged loads balance the lateral
 * force and its moment (statics), and they are a fixed point: a typed-coefficient rotor built
 * from the reported coefficients, solved by core_static_solve alone, has the same reactions. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/bearing_geom.h"
#include "core/bearing_load.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/static.h"
#include "tests/t.h"

#define BL_PI    3.14159265358979323846
#define BL_OMEGA (125.0 * BL_PI / 30.0) /* rad/s */
#define BL_FX    41700.0                /* N, lateral force on the runner */
#define BL_FY    (-12300.0)
#define BL_ZT    5.9 /* m, runner */

typedef struct bl_rig {
    core_section sec;
    core_bearing brg[3];
    core_bearing_geom geom[3];
    core_unit u;
    core_bearing_eval *ev[3];
} bl_rig;

static void bl_tilt(core_bearing_geom *g, double d, double preload)
{
    memset(g, 0, sizeof *g);
    g->kind = CORE_BEARING_KIND_TILT;
    g->tilt.diameter = d;
    g->tilt.length = 0.27;
    g->tilt.clearance = 3.15e-4;
    g->tilt.viscosity = 0.0283;
    g->tilt.pads = 8;
    g->tilt.pad_arc = 38.0 * BL_PI / 180.0;
    g->tilt.pivot_offset = 0.6;
    g->tilt.preload = preload;
    g->tilt.first_pivot = 22.5 * BL_PI / 180.0;
    g->min_speed = 0.65;
    g->load_from_static = 1;
    g->load_min_force = -1; /* default rule */
}

static void bl_short(core_bearing_geom *g)
{
    memset(g, 0, sizeof *g);
    g->kind = CORE_BEARING_KIND_PLAIN;
    g->plain.model = CORE_PLAIN_SHORT;
    g->plain.diameter = 0.82;
    g->plain.length = 0.31;
    g->plain.clearance = 3.9e-4;
    g->plain.viscosity = 0.0291;
    g->min_speed = 0.65;
    g->load_from_static = 1;
    g->load_min_force = -1;
}

/* A 6.3 m shaft, runner force at z = 5.9 m, n bearings at z[] with geometries set by the
 * caller in r->geom (or typed when typed[b]). */
static void bl_unit(bl_rig *r, size_t n, const double *z)
{
    memset(&r->sec, 0, sizeof r->sec);
    r->sec.length = 6.3;
    r->sec.outer_diameter = 0.71;
    r->sec.E = 2.06e11;
    r->sec.G = 2.06e11 / 2.6;
    r->sec.rho = 7850;
    r->sec.elements = 9;
    memset(&r->u, 0, sizeof r->u);
    for (size_t b = 0; b < n; b++) {
        memset(&r->brg[b], 0, sizeof r->brg[b]);
        r->brg[b].z = z[b];
        r->brg[b].geometry = &r->geom[b];
        r->ev[b] = NULL;
    }
    r->u.n_sections = 1;
    r->u.sections = &r->sec;
    r->u.n_bearings = n;
    r->u.bearings = r->brg;
    r->u.has_turbine = 1;
    r->u.turbine.z = BL_ZT;
    r->u.turbine.radius = 1.9;
    r->u.turbine.lateral_fx = BL_FX;
    r->u.turbine.lateral_fy = BL_FY;
}

static int bl_evals(bl_rig *r)
{
    for (size_t b = 0; b < r->u.n_bearings; b++) {
        r->ev[b] = core_bearing_eval_create(&r->geom[b], NULL, NULL);
        if (!r->ev[b])
            return 0;
    }
    return 1;
}

static void bl_free(bl_rig *r)
{
    for (size_t b = 0; b < r->u.n_bearings; b++)
        core_bearing_eval_destroy(r->ev[b]);
}

/* max |a - b| / max |b| over the 2 x 2 blocks. */
static double bl_blk(const double a[2][2], const double b[2][2])
{
    double d = 0, m = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            d = fmax(d, fabs(a[i][j] - b[i][j]));
            m = fmax(m, fabs(b[i][j]));
        }
    return d / m;
}

T_TEST(bearingload_two_bearings_lever_rule)
{
    bl_rig r;
    const double z[2] = {0.45, 4.35};
    bl_unit(&r, 2, z);
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_short(&r.geom[1]);
    T_CHECK(bl_evals(&r));
    core_err err;
    core_err_clear(&err);
    core_bearing_load_ws *ws = core_bearing_load_ws_create(&r.u, &err);
    core_bearing_result res[2];
    int cl[2] = {-1, -1};
    size_t it = 0, bad = 7;
    core_code rc =
        ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, cl, &it, &bad, &err)
           : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    if (rc == CORE_OK) {
        /* statics: the lever rule about bearing 1 */
        double s2 = (BL_ZT - z[0]) / (z[1] - z[0]), s1 = 1 - s2;
        T_CHECK_REL(res[1].load[0], s2 * BL_FX, 1e-9);
        T_CHECK_REL(res[1].load[1], s2 * BL_FY, 1e-9);
        T_CHECK_REL(res[0].load[0], s1 * BL_FX, 1e-9);
        T_CHECK_REL(res[0].load[1], s1 * BL_FY, 1e-9);
        T_CHECK_EQ(cl[0], 0);
        T_CHECK_EQ(cl[1], 0);
        T_CHECK(it >= 1 && it <= 3); /* the rigid start is already exact */
        /* the same bearings given those loads by their load law */
        for (size_t b = 0; b < 2; b++) {
            core_bearing_geom g = r.geom[b];
            double s = b ? s2 : s1;
            g.load_from_static = 0;
            g.load_force = fabs(s) * hypot(BL_FX, BL_FY);
            g.load_direction = atan2(s * BL_FY, s * BL_FX);
            core_bearing_eval *ev = core_bearing_eval_create(&g, NULL, NULL);
            core_bearing_result typed;
            T_CHECK(ev && core_bearing_eval_solve(ev, BL_OMEGA, 0, &typed, NULL, NULL) == CORE_OK);
            if (ev) {
                T_CHECK_ABS(bl_blk(res[b].coef.k, typed.coef.k), 0, 1e-9);
                T_CHECK_ABS(bl_blk(res[b].coef.c, typed.coef.c), 0, 1e-9);
                T_CHECK_REL(res[b].eccentricity_ratio, typed.eccentricity_ratio, 1e-9);
            }
            core_bearing_eval_destroy(ev);
        }
        /* lower speed, warm start from these loads: the same reactions (statics) */
        rc =
            core_bearing_load_solve(ws, r.ev, 0.5 * BL_OMEGA, 1, 0, NULL, res, cl, &it, NULL, &err);
        T_CHECK_EQ(rc, CORE_OK);
        T_CHECK_REL(res[1].load[0], s2 * BL_FX, 1e-9);
        T_CHECK_REL(res[0].load[1], s1 * BL_FY, 1e-9);
        /* below min_speed: solved there, clamped */
        rc = core_bearing_load_solve(ws, r.ev, 0.3, 1, 0, NULL, res, cl, &it, NULL, &err);
        T_CHECK_EQ(rc, CORE_OK);
        T_CHECK_EQ(cl[0], 1);
        T_CHECK_REL(res[0].omega, 0.65, 0);
    }
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
}

/* Reactions and magnetic pull of the rotor with bearings typed at res[].coef, by
 * core_static_solve alone (independent of core/bearing_load.c). */
static int
bl_typed_static(const bl_rig *r, const core_bearing_result *res, double *react, double mag[4])
{
    core_bearing brg[3];
    core_unit u = r->u;
    for (size_t b = 0; b < u.n_bearings; b++) {
        brg[b] = r->brg[b];
        brg[b].geometry = NULL;
        brg[b].coef = res[b].coef;
    }
    u.bearings = brg;
    core_model *m = NULL;
    if (core_model_create(&u, &m, NULL) != CORE_OK)
        return 0;
    core_static_ws *sws = core_static_ws_create(m, NULL);
    core_static_result *sr = core_static_result_create(m, 1, NULL);
    int ok = sws && sr &&
             core_static_solve(m, BL_OMEGA, NULL, NULL, sws, NULL, NULL, sr, NULL) == CORE_OK &&
             sr->found;
    if (ok) {
        memcpy(react, sr->bearing_load, 2 * u.n_bearings * sizeof *react);
        memcpy(mag, sr->magnetic, sizeof sr->magnetic);
    }
    core_static_result_destroy(sr);
    core_static_ws_destroy(sws);
    core_model_destroy(m);
    return ok;
}

static int bl_typed_reactions(const bl_rig *r, const core_bearing_result *res, double *react)
{
    double mag[4];
    return bl_typed_static(r, res, react, mag);
}

T_TEST(bearingload_three_bearings_balance_and_fixed_point)
{
    bl_rig r;
    const double z[3] = {0.35, 2.45, 4.85};
    bl_unit(&r, 3, z);
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_tilt(&r.geom[1], 1.07, 0.18);
    bl_tilt(&r.geom[2], 0.87, 0.33);
    T_CHECK(bl_evals(&r));
    core_bearing_load_ws *ws = core_bearing_load_ws_create(&r.u, NULL);
    core_bearing_result res[3];
    size_t it = 0;
    core_bearing_load_params par = {1e-11, 0}; /* tighter than the default 1e-8 */
    core_code rc =
        ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, &par, res, NULL, &it, NULL, NULL)
           : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    if (rc == CORE_OK) {
        /* force and moment balance with the runner force (statics) */
        double fx = 0, fy = 0, mx = 0, my = 0, scale = hypot(BL_FX, BL_FY);
        for (size_t b = 0; b < 3; b++) {
            fx += res[b].load[0];
            fy += res[b].load[1];
            mx += z[b] * res[b].load[0];
            my += z[b] * res[b].load[1];
        }
        T_CHECK_ABS(fx - BL_FX, 0, 1e-9 * scale);
        T_CHECK_ABS(fy - BL_FY, 0, 1e-9 * scale);
        T_CHECK_ABS(mx - BL_ZT * BL_FX, 0, 1e-9 * scale * BL_ZT);
        T_CHECK_ABS(my - BL_ZT * BL_FY, 0, 1e-9 * scale * BL_ZT);
        /* indeterminate: the shares depend on the load-dependent stiffness (iterations) */
        T_CHECK(it >= 2 && it < CORE_BEARING_LOAD_MAX_ITER);
        /* fixed point: the rotor on the reported coefficients gives the reported loads */
        double react[6];
        T_CHECK(bl_typed_reactions(&r, res, react));
        double lmax = 0;
        for (size_t b = 0; b < 3; b++)
            lmax = fmax(lmax, hypot(res[b].load[0], res[b].load[1]));
        for (size_t b = 0; b < 3; b++) {
            T_CHECK_ABS(react[2 * b] - res[b].load[0], 0, 1e-8 * lmax);
            T_CHECK_ABS(react[2 * b + 1] - res[b].load[1], 0, 1e-8 * lmax);
        }
        /* and the coefficients are those of the film at the reported loads */
        for (size_t b = 0; b < 3; b++) {
            core_bearing_eval *ev = core_bearing_eval_create(&r.geom[b], NULL, NULL);
            core_bearing_result again;
            T_CHECK(ev && core_bearing_eval_solve_load(ev, BL_OMEGA, res[b].load, 0, &again, NULL,
                                                       NULL) == CORE_OK);
            if (ev)
                T_CHECK_ABS(bl_blk(res[b].coef.k, again.coef.k), 0, 1e-9);
            core_bearing_eval_destroy(ev);
        }
    }
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
}

/* Nonlinear magnetic pull with stator eccentricity beside the runner force: the loads balance
 * both (the pull taken from an independent static solve on the reported coefficients), and
 * they are a fixed point. */
T_TEST(bearingload_magnetic_pull)
{
    bl_rig r;
    const double z[3] = {0.35, 2.45, 4.85};
    bl_unit(&r, 3, z);
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_tilt(&r.geom[1], 1.07, 0.18);
    bl_tilt(&r.geom[2], 0.87, 0.33);
    r.u.has_generator = 1;
    r.u.generator.hub_z = 1.55;
    r.u.generator.rim_height = 1.15;
    r.u.generator.rim_offset = 0.12;
    r.u.generator.air_gap = 0.0125;
    r.u.generator.model = CORE_UMP_NONLINEAR;
    r.u.generator.law = CORE_UMP_RADIAL;
    r.u.generator.k_radial = 4.35e7;
    r.u.generator.stator_ecc_x = -1.15e-3;
    r.u.generator.stator_ecc_y = 0.45e-3;
    T_CHECK(bl_evals(&r));
    core_bearing_load_ws *ws = core_bearing_load_ws_create(&r.u, NULL);
    core_bearing_result res[3];
    core_bearing_load_params par = {1e-11, 0};
    core_code rc =
        ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, &par, res, NULL, NULL, NULL, NULL)
           : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    double react[6], mag[4];
    T_CHECK(rc == CORE_OK && bl_typed_static(&r, res, react, mag));
    if (rc == CORE_OK) {
        /* the pull is there: with e = 1.15 mm of 12.5 mm, kR e is about 50 kN */
        T_CHECK(hypot(mag[0], mag[1]) > 0.5 * 4.35e7 * 1.15e-3);
        double fx = 0, fy = 0, lmax = 0;
        for (size_t b = 0; b < 3; b++) {
            fx += res[b].load[0];
            fy += res[b].load[1];
            lmax = fmax(lmax, hypot(res[b].load[0], res[b].load[1]));
        }
        double scale = hypot(BL_FX, BL_FY) + hypot(mag[0], mag[1]);
        /* statics: the bearings carry the runner force and the pull */
        T_CHECK_ABS(fx - (BL_FX + mag[0]), 0, 1e-8 * scale);
        T_CHECK_ABS(fy - (BL_FY + mag[1]), 0, 1e-8 * scale);
        for (size_t b = 0; b < 3; b++) {
            T_CHECK_ABS(react[2 * b] - res[b].load[0], 0, 1e-8 * lmax);
            T_CHECK_ABS(react[2 * b + 1] - res[b].load[1], 0, 1e-8 * lmax);
        }
    }
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
}

T_TEST(bearingload_min_force)
{
    /* runner force exactly at bearing 2: bearing 1 carries nothing (statics) */
    bl_rig r;
    const double z[2] = {0.45, BL_ZT};
    bl_unit(&r, 2, z);
    bl_short(&r.geom[0]);
    bl_tilt(&r.geom[1], 0.93, 0.27);
    T_CHECK(bl_evals(&r));
    core_bearing_load_ws *ws = core_bearing_load_ws_create(&r.u, NULL);
    core_bearing_result res[2];
    core_code rc =
        ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, NULL, NULL)
           : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    double f = hypot(BL_FX, BL_FY);
    if (rc == CORE_OK) {
        T_CHECK_REL(res[1].load[0], BL_FX, 1e-9);
        /* plain default: 1 % of the largest static load */
        T_CHECK_REL(hypot(res[0].load[0], res[0].load[1]), CORE_BEARING_LOAD_MIN_REL * f, 1e-9);
    }
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
    /* an explicit min_force; tilting pads at the zero load are fine without one */
    bl_unit(&r, 2, z);
    bl_short(&r.geom[0]);
    r.geom[0].load_min_force = 2345.0;
    bl_tilt(&r.geom[1], 0.93, 0.27);
    T_CHECK(bl_evals(&r));
    ws = core_bearing_load_ws_create(&r.u, NULL);
    rc = ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, NULL, NULL)
            : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    if (rc == CORE_OK)
        T_CHECK_REL(hypot(res[0].load[0], res[0].load[1]), 2345.0, 1e-12);
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
    bl_unit(&r, 2, z);
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_tilt(&r.geom[1], 0.93, 0.27);
    T_CHECK(bl_evals(&r));
    ws = core_bearing_load_ws_create(&r.u, NULL);
    rc = ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, NULL, NULL)
            : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    if (rc == CORE_OK) {
        T_CHECK_ABS(hypot(res[0].load[0], res[0].load[1]), 0, 1e-9 * f);
        /* zero load: the preloaded pads centre the journal, isotropic direct stiffness */
        T_CHECK_ABS(res[0].eccentricity_ratio, 0, 1e-6);
        T_CHECK_REL(res[0].coef.k[1][1], res[0].coef.k[0][0], 1e-6);
        T_CHECK(res[0].coef.k[0][0] > 0);
    }
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
}

T_TEST(bearingload_errors)
{
    core_err err;
    core_err_clear(&err);
    core_unit empty;
    memset(&empty, 0, sizeof empty);
    T_CHECK(core_bearing_load_ws_create(&empty, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    bl_rig r;
    const double z[3] = {0.35, 2.45, 4.85};
    bl_unit(&r, 3, z);
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_tilt(&r.geom[1], 1.07, 0.18);
    bl_tilt(&r.geom[2], 0.87, 0.33);
    core_bearing_load_ws *ws = core_bearing_load_ws_create(&r.u, NULL);
    core_bearing_result res[3];
    /* no evaluators */
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    T_CHECK(bl_evals(&r));
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_load_solve(ws, r.ev, NAN, 0, 0, NULL, res, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    /* core_bearing_eval_solve_load's own refusals */
    const double l0[2] = {1000, 0}, lnan[2] = {NAN, 0};
    T_CHECK_EQ(core_bearing_eval_solve_load(r.ev[0], BL_OMEGA, NULL, 0, res, NULL, NULL),
               CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_solve_load(r.ev[0], -1.0, l0, 0, res, NULL, NULL), CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_solve_load(r.ev[0], BL_OMEGA, lnan, 0, res, NULL, NULL),
               CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_eval_solve_load(NULL, BL_OMEGA, l0, 0, res, NULL, NULL),
               CORE_E_INVALID);
    core_bearing_geom gbad = r.geom[0];
    gbad.load_min_force = NAN;
    T_CHECK(core_bearing_eval_create(&gbad, NULL, NULL) == NULL);
    T_CHECK_EQ(
        core_bearing_load_solve(NULL, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, NULL, NULL),
        CORE_E_INVALID);
    /* one iteration is not enough for an indeterminate rotor: NOCONV naming a bearing */
    core_bearing_load_params par = {0, 1};
    size_t bad = 99;
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, &par, res, NULL, NULL, &bad, &err),
               CORE_E_NOCONV);
    T_CHECK(bad < 3);
    T_CHECK(strstr(err.detail, "did not settle") != NULL);
    T_CHECK(strcmp(err.where, "bearing 1") == 0 || strcmp(err.where, "bearing 2") == 0 ||
            strcmp(err.where, "bearing 3") == 0);
    /* nothing loads the rotor: every static load is zero, and an unloaded plain film has no
     * stiffness (Ocvirk's closed form is singular there): refused, the bearing named */
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
    bl_unit(&r, 2, (const double[]){0.45, 4.35});
    r.u.turbine.lateral_fx = r.u.turbine.lateral_fy = 0;
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_short(&r.geom[1]);
    snprintf(r.brg[1].name, sizeof r.brg[1].name, "%s", "turbine guide");
    T_CHECK(bl_evals(&r));
    ws = core_bearing_load_ws_create(&r.u, NULL);
    bad = 99;
    core_err_clear(&err);
    core_code rc =
        core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, &bad, &err);
    T_CHECK(rc != CORE_OK);
    T_CHECK_EQ(bad, 1);
    T_CHECK(strcmp(err.where, "turbine guide") == 0);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK(strstr(err.detail, "min_force") != NULL);
    /* with a min_force it runs, at that load along +x */
    r.geom[1].load_min_force = 1234.5;
    core_bearing_eval_destroy(r.ev[1]);
    r.ev[1] = core_bearing_eval_create(&r.geom[1], NULL, NULL);
    rc = core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL, NULL, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_REL(res[1].load[0], 1234.5, 0);
    T_CHECK_ABS(res[1].load[1], 0, 0);
    T_CHECK_ABS(res[0].load[0], 0, 0);
    core_bearing_load_ws_destroy(ws);
    bl_free(&r);
}

T_TEST(bearingload_oom)
{
    bl_rig r;
    const double z[2] = {0.45, 4.35};
    bl_unit(&r, 2, z);
    bl_tilt(&r.geom[0], 0.93, 0.27);
    bl_tilt(&r.geom[1], 1.07, 0.18);
    T_CHECK(bl_evals(&r));
    core_bearing_result res[2];
    int failed = 0, succeeded = 0;
    for (long n = 1; n < 400 && !succeeded; n++) {
        core_fault_arm(n);
        core_bearing_load_ws *ws = core_bearing_load_ws_create(&r.u, NULL);
        core_code rc = ws ? core_bearing_load_solve(ws, r.ev, BL_OMEGA, 0, 0, NULL, res, NULL, NULL,
                                                    NULL, NULL)
                          : CORE_E_NOMEM;
        int hit = core_fault_hit();
        core_fault_arm(0);
        core_bearing_load_ws_destroy(ws);
        if (hit)
            failed += rc != CORE_OK;
        else
            succeeded = rc == CORE_OK;
    }
    T_CHECK(failed > 0);
    T_CHECK(succeeded);
    bl_free(&r);
}

/* Three typed bearings (high-entropy coefficients, cross-coupled) on the rig's shaft. */
static void bl_typed_unit(bl_rig *r)
{
    const double z[3] = {0.35, 2.45, 4.85};
    bl_unit(r, 3, z);
    const double k[3] = {2.35e8, 4.15e8, 3.05e8};
    for (size_t b = 0; b < 3; b++) {
        r->brg[b].geometry = NULL;
        r->brg[b].coef.k[0][0] = k[b];
        r->brg[b].coef.k[1][1] = 1.13 * k[b];
        r->brg[b].coef.k[0][1] = 0.071 * k[b];
        r->brg[b].coef.k[1][0] = -0.083 * k[b];
        r->brg[b].coef.c[0][0] = 2.15e6;
        r->brg[b].coef.c[1][1] = 2.45e6;
        r->brg[b].coef.m[0][0] = 135.0;
        r->brg[b].coef.m[1][1] = 135.0;
    }
}

/* Largest |a_i - b_i| of n values (NaN anywhere gives NaN: a failed <= check). */
static double max_diff(const double *a, const double *b, size_t n)
{
    double d = 0;
    for (size_t i = 0; i < n; i++) {
        double e = fabs(a[i] - b[i]);
        d = isnan(e) ? e : fmax(d, e);
        if (isnan(d))
            break;
    }
    return d;
}

/* core_static_solve_point is core_static_solve without the eigen-analysis: the same state,
 * tangent and reactions (the same arithmetic, so to rounding exactly), no modes. */
T_TEST(bearingload_static_point_equals_solve)
{
    bl_rig r;
    bl_typed_unit(&r);
    r.u.has_generator = 1;
    r.u.generator.hub_z = 1.55;
    r.u.generator.rim_height = 1.15;
    r.u.generator.rim_offset = 0.12;
    r.u.generator.air_gap = 0.0125;
    r.u.generator.model = CORE_UMP_NONLINEAR;
    r.u.generator.law = CORE_UMP_RADIAL;
    r.u.generator.k_radial = 4.35e7;
    r.u.generator.stator_ecc_x = -1.15e-3;
    r.u.generator.stator_ecc_y = 0.45e-3;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&r.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    size_t n = core_model_n_dof(m);
    core_static_ws *ws = core_static_ws_create(m, NULL);
    core_static_result *a = core_static_result_create(m, 4, NULL);
    core_static_result *p = core_static_result_create(m, 4, NULL);
    T_CHECK(ws && a && p);
    if (ws && a && p) {
        T_CHECK_EQ(core_static_solve(m, BL_OMEGA, NULL, NULL, ws, NULL, NULL, a, NULL), CORE_OK);
        p->modes->n_modes = 0;
        p->stable = 1;
        T_CHECK_EQ(core_static_solve_point(m, BL_OMEGA, NULL, NULL, ws, NULL, NULL, p, NULL),
                   CORE_OK);
        T_CHECK(a->found && p->found);
        T_CHECK(a->modes->n_modes > 0);
        T_CHECK_EQ(p->modes->n_modes, 0); /* not computed */
        T_CHECK_EQ(p->stable, 0);
        T_CHECK_EQ(p->steps, a->steps);
        T_CHECK_EQ(p->iterations, a->iterations);
        double qm = 0, km = 0, lm = 0;
        for (size_t i = 0; i < n; i++)
            qm = fmax(qm, fabs(a->q[i]));
        for (size_t i = 0; i < n * n; i++)
            km = fmax(km, fabs(a->k_tangent[i]));
        for (size_t i = 0; i < 6; i++)
            lm = fmax(lm, fabs(a->bearing_load[i]));
        T_CHECK(qm > 0 && lm > 0);
        /* one check per array: the largest difference (element-wise checks would swamp the
         * runner's count) */
        T_CHECK(max_diff(p->q, a->q, n) <= 1e-14 * qm);
        T_CHECK(max_diff(p->k_tangent, a->k_tangent, n * n) <= 1e-14 * km);
        T_CHECK(max_diff(p->bearing_load, a->bearing_load, 6) <= 1e-14 * lm);
        for (int i = 0; i < 4; i++)
            T_CHECK_ABS(p->magnetic[i], a->magnetic[i], 1e-14 * fabs(a->magnetic[0]));
        T_CHECK_ABS(p->ecc_hub, a->ecc_hub, 1e-14);
    }
    core_static_result_destroy(p);
    core_static_result_destroy(a);
    core_static_ws_destroy(ws);
    core_model_destroy(m);
}

/* core_model_set_bearing_coef: assembly after the update equals that of a model built with
 * the new coefficients (an independent construction); bad arguments leave the model alone. */
T_TEST(bearingload_set_coef_equals_rebuild)
{
    bl_rig r;
    bl_typed_unit(&r);
    r.u.damping_mass = 0.37;
    r.u.damping_stiffness = 2.15e-4;
    core_model *m = NULL, *ref = NULL;
    T_CHECK_EQ(core_model_create(&r.u, &m, NULL), CORE_OK);
    core_bearing_coef c = r.brg[1].coef;
    c.k[0][0] = 6.85e8;
    c.k[1][1] = 7.15e8;
    c.k[0][1] = 3.3e7;
    c.k[1][0] = -2.9e7;
    c.c[0][0] = 3.45e6;
    c.c[0][1] = 1.7e5;
    c.m[1][1] = 215.0;
    r.brg[1].coef = c;
    T_CHECK_EQ(core_model_create(&r.u, &ref, NULL), CORE_OK);
    if (!m || !ref) {
        core_model_destroy(ref);
        core_model_destroy(m);
        return;
    }
    c.omega = 47.0; /* ignored */
    T_CHECK_EQ(core_model_set_bearing_coef(m, 1, &c, NULL), CORE_OK);
    size_t n = core_model_n_dof(m);
    T_CHECK_EQ(n, core_model_n_dof(ref));
    double *A = core_malloc(8 * n * n * sizeof *A);
    T_CHECK(A != NULL);
    if (A) {
        double *B = A + 4 * n * n;
        T_CHECK_EQ(
            core_model_assemble(m, BL_OMEGA, A, A + n * n, A + 2 * n * n, A + 3 * n * n, NULL),
            CORE_OK);
        T_CHECK_EQ(
            core_model_assemble(ref, BL_OMEGA, B, B + n * n, B + 2 * n * n, B + 3 * n * n, NULL),
            CORE_OK);
        for (size_t k = 0; k < 4; k++) {
            double mx = 0;
            for (size_t i = 0; i < n * n; i++)
                mx = fmax(mx, fabs(B[k * n * n + i]));
            T_CHECK(max_diff(A + k * n * n, B + k * n * n, n * n) <= 1e-14 * mx);
        }
        /* errors: out of range, NULL, non-finite (model unchanged), a speed table */
        core_err e;
        core_err_clear(&e);
        T_CHECK_EQ(core_model_set_bearing_coef(m, 3, &c, &e), CORE_E_INVALID);
        T_CHECK_EQ(e.code, CORE_E_INVALID);
        T_CHECK_EQ(core_model_set_bearing_coef(NULL, 0, &c, NULL), CORE_E_INVALID);
        T_CHECK_EQ(core_model_set_bearing_coef(m, 0, NULL, NULL), CORE_E_INVALID);
        core_bearing_coef bad = c;
        bad.c[1][0] = NAN;
        T_CHECK_EQ(core_model_set_bearing_coef(m, 1, &bad, NULL), CORE_E_NONFINITE);
        core_bearing_coef got;
        core_model_bearing_coef(m, 1, BL_OMEGA, &got);
        T_CHECK_REL(got.c[1][0], c.c[1][0], 1e-15);
        T_CHECK_REL(got.k[0][0], 6.85e8, 1e-15);
        core_model_destroy(ref);
        ref = NULL;
        core_bearing_coef rows[2] = {c, c};
        rows[0].omega = 10.0;
        rows[1].omega = 20.0;
        r.brg[2].n_table = 2;
        r.brg[2].table = rows;
        T_CHECK_EQ(core_model_create(&r.u, &ref, NULL), CORE_OK);
        T_CHECK_EQ(core_model_set_bearing_coef(ref, 2, &c, NULL), CORE_E_INVALID);
    }
    core_free(A);
    core_model_destroy(ref);
    core_model_destroy(m);
}
