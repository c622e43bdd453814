/* tests/core/test_papers_bde.c — claims of papers B, D and E about the eccentric generator,
 * reproduced with the stationary point (core/static) and its linearization (core/linearize).
 *
 * Unit: paper D Table 1 (the 70 MW generator of papers B and D): rigid rotor m = 336000 kg,
 * Jp = 5.3e6, Jt = 3.3e6 kg m^2 at z = alpha L on a massless Euler-Bernoulli shaft L = 6.5 m
 * with I = 0.0201 m^4 (d = 0.799938 m), E = 2e11 Pa, bearings k1 = k2 = 7e8 N/m, rim height
 * h = 3 m, ke = 329.3e6 N/m, C = 0.003 K. D omits the air gap: dR = 22 mm is our choice, and
 * the last test shows that results in fractions of dR do not depend on it with ke fixed
 * (MODEL §5). D's e' is the hub's own displacement |q_hub| / dR under stator eccentricity
 * u_ie = (e_s, 0, 0, 0). l is ours (rim centre below the hub positive; D's sign is opposite). */
#include <math.h>
#include <string.h>

#include "core/linearize.h"
#include "core/static.h"
#include "tests/t.h"

typedef struct d_unit {
    core_section sec[2];
    core_rigid_body body;
    core_bearing brg[2];
    core_unit unit;
} d_unit;

static void d_init(d_unit *d, double alpha, double l_over_h, double es_frac, double air_gap)
{
    memset(d, 0, sizeof *d);
    const double L = 6.5, od = 0.799938;
    for (int i = 0; i < 2; i++)
        d->sec[i] = (core_section){
            i == 0 ? alpha * L : (1 - alpha) * L, od, 0.0, 2.0e11, 2.0e11 / 2.6, 0.0, 1};
    d->body = (core_rigid_body){"rotor", alpha * L, 336000, 5.3e6, 3.3e6, 0.0, 0.0};
    d->brg[1].z = L;
    for (int i = 0; i < 2; i++)
        d->brg[i].coef.k[0][0] = d->brg[i].coef.k[1][1] = 7.0e8;
    d->unit.theory = CORE_THEORY_EULER_BERNOULLI;
    d->unit.n_sections = 2;
    d->unit.sections = d->sec;
    d->unit.n_bodies = 1;
    d->unit.bodies = &d->body;
    d->unit.n_bearings = 2;
    d->unit.bearings = d->brg;
    d->unit.has_generator = 1;
    d->unit.generator = (core_generator){.hub_z = alpha * L,
                                         .rim_height = 3.0,
                                         .rim_offset = 3.0 * l_over_h,
                                         .air_gap = air_gap,
                                         .model = CORE_UMP_NONLINEAR,
                                         .law = CORE_UMP_RADIAL,
                                         .k_radial = 329.3e6,
                                         .stator_ecc_x = es_frac * air_gap};
    d->unit.damping_stiffness = 0.003;
}

typedef struct d_out {
    int found, stable;
    double disp_hub, ecc_hub, ecc_top, ecc_bottom;
} d_out;

static d_out d_solve(double alpha, double l_over_h, double es_frac, double air_gap)
{
    d_unit d;
    d_init(&d, alpha, l_over_h, es_frac, air_gap);
    d_out o = {-1, -1, NAN, NAN, NAN, NAN};
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&d.unit, &m, NULL), CORE_OK);
    core_static_ws *ws = core_static_ws_create(m, NULL);
    core_static_result *r = core_static_result_create(m, 4, NULL);
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_static_solve(m, 13.09, NULL, NULL, ws, NULL, NULL, r, &e), CORE_OK);
    if (e.code == CORE_OK)
        o = (d_out){r->found,   r->stable,      r->disp_hub,
                    r->ecc_hub, r->ecc_rim_top, r->ecc_rim_bottom};
    core_static_result_destroy(r);
    core_static_ws_destroy(ws);
    core_model_destroy(m);
    return o;
}

T_TEST(papers_d_neglecting_offset_underestimates_response)
{
    /* D §6 (Figs 8-10): ignoring the rim offset underestimates the rotor's response e'.
     * alpha = 0.5 is mirror-symmetric about mid-span: +l and -l give the same e'. The
     * underestimate grows with alpha (D: 14 % at alpha 0.5, 72 % at alpha 0.7, |l/h| = 0.2;
     * here at 3 % stator eccentricity for a rim moved towards mid-span). */
    d_out c0 = d_solve(0.5, 0.0, 0.03, 0.022), cp = d_solve(0.5, 0.2, 0.03, 0.022);
    d_out cm = d_solve(0.5, -0.2, 0.03, 0.022);
    T_CHECK(c0.found == 1 && cp.found == 1 && cm.found == 1);
    T_CHECK_REL(cp.disp_hub, cm.disp_hub, 1e-9);
    T_CHECK(cp.disp_hub > c0.disp_hub);
    d_out s0 = d_solve(0.7, 0.0, 0.03, 0.022), s1 = d_solve(0.7, -0.2, 0.03, 0.022);
    T_CHECK(s0.found == 1 && s1.found == 1);
    T_CHECK(s1.disp_hub > s0.disp_hub);
    T_CHECK(s1.disp_hub / s0.disp_hub > cp.disp_hub / c0.disp_hub);
    /* the stationary points on the physical branch are stable (C = gamma K, symmetric pull) */
    T_CHECK(c0.stable == 1 && cp.stable == 1 && s1.stable == 1);
    /* a rim off the hub tilts with it: its two ends see different air gaps */
    T_CHECK(fabs(cp.ecc_top - cp.ecc_bottom) > 1e-3);
    T_CHECK_REL(c0.ecc_top, c0.ecc_bottom, 1e-9); /* l = 0 at mid-span: no tilt */
}

T_TEST(papers_d_few_configurations_survive_five_percent)
{
    /* D's conclusion: only a few rotor configurations allow a stator eccentricity above 5 %
     * of the air gap. At alpha = 0.5 the centred rim has a stationary point at 5 %, an offset
     * of |l/h| = 0.2 has none (the rotor is pulled onto the stator), and at 3 % both do. */
    T_CHECK_EQ(d_solve(0.5, 0.0, 0.05, 0.022).found, 1);
    T_CHECK_EQ(d_solve(0.5, 0.2, 0.05, 0.022).found, 0);
    T_CHECK_EQ(d_solve(0.5, -0.2, 0.05, 0.022).found, 0);
    T_CHECK_EQ(d_solve(0.5, 0.2, 0.03, 0.022).found, 1);
}

T_TEST(papers_d_fractions_independent_of_air_gap)
{
    /* MODEL §5: with ke fixed, f = ke dR eps g(eps) and all displacements scale with dR, so
     * eccentricities as fractions of the air gap do not depend on it */
    d_out a = d_solve(0.6, 0.27, 0.037, 0.022), b = d_solve(0.6, 0.27, 0.037, 0.0374);
    T_CHECK(a.found == 1 && b.found == 1);
    T_CHECK_REL(b.disp_hub, a.disp_hub, 1e-9);
    T_CHECK_REL(b.ecc_hub, a.ecc_hub, 1e-9);
    T_CHECK_REL(b.ecc_top, a.ecc_top, 1e-9);
    T_CHECK_REL(b.ecc_bottom, a.ecc_bottom, 1e-9);
}

T_TEST(papers_b_linearized_stability_speed_independent)
{
    /* B/D: with C = gamma K and a symmetric pull, stability at the stationary point is that of
     * K - d f_e / d q, whatever the speed: the linearized modal analysis at 0 and 500 rpm
     * agrees (stable); beyond the critical pull at alpha = 0.5, l = 0.4 h, there is no
     * stationary point at any speed (CORE_E_NOCONV from the linearized analysis). */
    const double speeds[2] = {0.0, 52.36};
    for (int c = 0; c < 2; c++) {
        d_unit d;
        d_init(&d, 0.5, c == 0 ? 0.1 : 0.4, 0.03, 0.022);
        core_model *m = NULL;
        core_linearized *lin = NULL;
        T_CHECK_EQ(core_model_create(&d.unit, &m, NULL), CORE_OK);
        T_CHECK_EQ(core_linearized_create(m, NULL, &lin, NULL), CORE_OK);
        const core_model *lm = core_linearized_model(lin);
        core_eig_ws *ws = core_eig_ws_create(lm, NULL);
        core_modes *md = core_modes_create(core_model_n_dof(lm), core_model_n_nodes(lm), 4, NULL);
        for (int s = 0; s < 2; s++) {
            core_err e;
            core_err_clear(&e);
            core_code rc = core_eig_modes(lm, speeds[s], ws, md, &e);
            if (c == 0) {
                T_CHECK_EQ(rc, CORE_OK);
                T_CHECK_EQ(md->stable, 1);
            } else {
                T_CHECK_EQ(rc, CORE_E_NOCONV);
                T_CHECK_STR(e.where, "stationary point");
            }
        }
        core_modes_destroy(md);
        core_eig_ws_destroy(ws);
        core_linearized_destroy(lin);
        core_model_destroy(m);
    }
}
