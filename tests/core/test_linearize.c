/* tests/core/test_linearize.c — linearization of the nonlinear pull about the stationary point
 * (core/linearize, MODEL §5 last bullets).
 *
 * Reference: the scalar analog of tests/core/test_static.c, solved independently here. A
 * rigid rotor at z = aL on a massless Euler-Bernoulli shaft in bearings k1 (z = 0), k2 (z = L),
 * point pull at the hub (h = 0, l = 0), stator eccentricity e0 along x. The hub's translational
 * flexibility is A = L^3 a^2 b^2 / (3 EI) + a^2 / k2 + b^2 / k1 (MODEL §2), and the stationary
 * air-gap eccentricity eps solves phi(eps) = eps - kappa eps (1 - eps^2)^(-3/2) = eps0,
 * kappa = ke A (bisection below). The radial law f = ke u g(|u|/dR), g(r) = (1 - r^2)^(-3/2),
 * differentiated at u = (eps dR, 0):
 *   d fx / d x = ke (g + r g'(r)) = ke (1 + 2 eps^2) (1 - eps^2)^(-5/2),
 *   d fy / d y = ke g(eps) = ke (1 - eps^2)^(-3/2),   all other entries 0 (no rim, no tilt). */
#include <math.h>
#include <string.h>

#include "core/eig.h"
#include "core/linearize.h"
#include "core/mem.h"
#include "tests/t.h"

typedef struct lin_analog {
    core_section sec;
    core_rigid_body body;
    core_bearing brg[2];
    core_bearing_coef table[2];
    core_unit unit;
} lin_analog;

static const double LA_L = 5.137, LA_ALPHA = 0.4137, LA_OD = 0.4813, LA_E = 2.06e11;
static const double LA_K1 = 7.31e8, LA_K2 = 5.17e8, LA_DR = 0.0123, LA_EPS0 = 0.0537;
static const double LA_W1 = 104.7, LA_K1_HI = 1.6 * 7.31e8; /* k1 table end point */

static void la_init(lin_analog *a, double ke, core_ump_model model, int speed_table)
{
    memset(a, 0, sizeof *a);
    a->sec = (core_section){LA_L, LA_OD, 0.0, LA_E, LA_E / 2.6, 0.0, 3};
    a->body = (core_rigid_body){"rotor", LA_ALPHA * LA_L, 8.131e4, 3.117e5, 1.713e5, 0.0, 0.0};
    a->brg[0].z = 0.0;
    a->brg[0].coef.k[0][0] = a->brg[0].coef.k[1][1] = LA_K1;
    if (speed_table) {
        a->table[0].omega = 0.0;
        a->table[0].k[0][0] = a->table[0].k[1][1] = LA_K1;
        a->table[1].omega = LA_W1;
        a->table[1].k[0][0] = a->table[1].k[1][1] = LA_K1_HI;
        a->brg[0].n_table = 2;
        a->brg[0].table = a->table;
    }
    a->brg[1].z = LA_L;
    a->brg[1].coef.k[0][0] = a->brg[1].coef.k[1][1] = LA_K2;
    a->unit.theory = CORE_THEORY_EULER_BERNOULLI;
    a->unit.n_sections = 1;
    a->unit.sections = &a->sec;
    a->unit.n_bodies = 1;
    a->unit.bodies = &a->body;
    a->unit.n_bearings = 2;
    a->unit.bearings = a->brg;
    a->unit.has_generator = 1;
    a->unit.generator.hub_z = LA_ALPHA * LA_L;
    a->unit.generator.air_gap = LA_DR;
    a->unit.generator.model = model;
    a->unit.generator.k_radial = ke;
    a->unit.generator.stator_ecc_x = LA_EPS0 * LA_DR;
    a->unit.damping_stiffness = 0.003;
}

/* hub flexibility with upper bearing stiffness k1 */
static double la_flex(double k1)
{
    double Ia = 3.14159265358979323846 * pow(LA_OD, 4) / 64.0, al = LA_ALPHA, be = 1 - LA_ALPHA;
    return pow(LA_L, 3) * al * al * be * be / (3 * LA_E * Ia) + al * al / LA_K2 + be * be / k1;
}

static double la_phi(double kappa, double e)
{
    return e - kappa * e * pow(1 - e * e, -1.5);
}

/* the stable root: phi rises from 0 up to the fold, so bisect on (0, fold) */
static double la_root(double kappa, double eps0)
{
    double lo = 0, hi = 1 - 1e-15;
    for (int i = 0; i < 200; i++) { /* fold: phi' = 0 */
        double m = 0.5 * (lo + hi);
        if (1 - kappa * (1 + 2 * m * m) * pow(1 - m * m, -2.5) > 0)
            lo = m;
        else
            hi = m;
    }
    double top = lo;
    lo = 0;
    hi = top;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (la_phi(kappa, m) < eps0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static void la_check_jac(const double *jac, double ke, double eps, double scale)
{
    double jxx = ke * (1 + 2 * eps * eps) * pow(1 - eps * eps, -2.5);
    double jyy = ke * pow(1 - eps * eps, -1.5);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double want = i == 0 && j == 0 ? jxx : i == 1 && j == 1 ? jyy : 0.0;
            T_CHECK_ABS(jac[i + 4 * j], want, 1e-9 * scale);
        }
}

T_TEST(linearize_jacobian_closed_form)
{
    lin_analog a;
    double A = la_flex(LA_K1), ke = 0.5813 / A; /* kappa 0.5813, below the fold for eps0 */
    la_init(&a, ke, CORE_UMP_NONLINEAR, 0);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    double jac[16];
    core_err e;
    core_err_clear(&e);
    double eps = la_root(ke * A, LA_EPS0);
    T_CHECK(eps > LA_EPS0 && eps < 0.5);
    T_CHECK_EQ(core_linearize_pull(m, 23.7, NULL, jac, &e), CORE_OK);
    la_check_jac(jac, ke, eps, ke);
    core_model_destroy(m);
}

T_TEST(linearize_speed_dependent_stationary_point)
{
    /* k1 rises with speed (speed_table): the stationary point, hence J, differ per speed, and
     * the wrapped model's K is K_struct(omega) - J(omega) in the hub block, K_struct elsewhere */
    lin_analog a;
    double ke = 0.6211 / la_flex(LA_K1);
    la_init(&a, ke, CORE_UMP_NONLINEAR, 1);
    core_model *base = NULL;
    core_linearized *lin = NULL;
    T_CHECK_EQ(core_model_create(&a.unit, &base, NULL), CORE_OK);
    T_CHECK_EQ(core_linearized_create(base, NULL, &lin, NULL), CORE_OK);
    if (!lin) {
        core_model_destroy(base);
        return;
    }
    const core_model *lm = core_linearized_model(lin);
    size_t n = core_model_n_dof(base), h = core_dof(core_model_generator_node(base), 0);
    T_CHECK_EQ(core_model_n_dof(lm), n);
    double *K0 = core_malloc(n * n * sizeof(double)), *K1 = core_malloc(n * n * sizeof(double));
    const double speeds[2] = {0.0, 61.9};
    double jxx_seen[2];
    for (int s = 0; s < 2; s++) {
        double k1 = LA_K1 + (LA_K1_HI - LA_K1) * speeds[s] / LA_W1;
        double eps = la_root(ke * la_flex(k1), LA_EPS0);
        T_CHECK_EQ(core_model_assemble(base, speeds[s], NULL, NULL, NULL, K0, NULL), CORE_OK);
        T_CHECK_EQ(core_model_assemble(lm, speeds[s], NULL, NULL, NULL, K1, NULL), CORE_OK);
        double jac[16];
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                int in_hub = i >= h && i < h + 4 && j >= h && j < h + 4;
                if (in_hub)
                    jac[(i - h) + 4 * (j - h)] = K0[i + j * n] - K1[i + j * n];
                else
                    T_CHECK_EQ(K1[i + j * n] == K0[i + j * n], 1);
            }
        la_check_jac(jac, ke, eps, ke);
        jxx_seen[s] = jac[0];
    }
    /* stiffer bearing -> smaller eccentricity -> smaller negative stiffness */
    T_CHECK(jxx_seen[1] < jxx_seen[0]);
    /* the linearized eigen-analysis runs on the wrapped model, and with C = gamma K and a
     * symmetric J it is stable at both speeds (stable branch, MODEL §5) */
    core_eig_ws *ws = core_eig_ws_create(lm, NULL);
    core_modes *md = core_modes_create(n, core_model_n_nodes(lm), 6, NULL);
    for (int s = 0; s < 2; s++) {
        T_CHECK_EQ(core_eig_modes(lm, speeds[s], ws, md, NULL), CORE_OK);
        T_CHECK_EQ(md->stable, 1);
    }
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    core_free(K1);
    core_free(K0);
    core_linearized_destroy(lin);
    core_model_destroy(base);
}

T_TEST(linearize_errors)
{
    lin_analog a;
    double A = la_flex(LA_K1);
    core_model *m = NULL;
    core_linearized *lin = NULL;
    core_err e;
    double jac[16];
    /* a linear unit: K_M itself, and no wrapping (nothing to linearize) */
    la_init(&a, 0.43 / A, CORE_UMP_LINEAR, 0);
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    T_CHECK_EQ(core_linearize_pull(m, 0.0, NULL, jac, NULL), CORE_OK);
    T_CHECK_REL(jac[0], 0.43 / A, 1e-15);
    T_CHECK_REL(jac[5], 0.43 / A, 1e-15);
    core_err_clear(&e);
    T_CHECK_EQ(core_linearized_create(m, NULL, &lin, &e), CORE_E_INVALID);
    T_CHECK(lin == NULL);
    T_CHECK_EQ(core_linearized_create(m, NULL, NULL, NULL), CORE_E_INVALID);
    core_model_destroy(m);
    /* no pull */
    la_init(&a, 0.43 / A, CORE_UMP_NONE, 0);
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    core_err_clear(&e);
    T_CHECK_EQ(core_linearize_pull(m, 0.0, NULL, jac, &e), CORE_E_INVALID);
    core_model_destroy(m);
    /* no generator: core_model_create_km refuses */
    a.unit.has_generator = 0;
    core_err_clear(&e);
    T_CHECK_EQ(core_model_create_km(&a.unit, NULL, NULL, &m, &e), CORE_E_INVALID);
    T_CHECK(m == NULL);
    /* beyond the fold (kappa 0.9 is above the critical 0.7152 for eps0 = 0.0537): no
     * stationary point, the linearized analysis fails and says so */
    la_init(&a, 0.9 / A, CORE_UMP_NONLINEAR, 0);
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    core_err_clear(&e);
    T_CHECK_EQ(core_linearize_pull(m, 0.0, NULL, jac, &e), CORE_E_NOCONV);
    T_CHECK_STR(e.where, "stationary point");
    T_CHECK(strstr(e.detail, "no stationary point at 0 rpm") != NULL);
    T_CHECK_EQ(core_linearized_create(m, NULL, &lin, NULL), CORE_OK);
    core_eig_ws *ws = core_eig_ws_create(core_linearized_model(lin), NULL);
    core_modes *md = core_modes_create(core_model_n_dof(m), core_model_n_nodes(m), 4, NULL);
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes(core_linearized_model(lin), 10.0, ws, md, &e), CORE_E_NOCONV);
    T_CHECK(strstr(e.detail, "95.493 rpm") != NULL);
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    core_linearized_destroy(lin);
    core_linearized_destroy(NULL);
    core_model_destroy(m);
}

T_TEST(linearize_out_of_memory)
{
    lin_analog a;
    la_init(&a, 0.5 / la_flex(LA_K1), CORE_UMP_NONLINEAR, 0);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    int failed_once = 0;
    for (long k = 1; k < 100; k++) {
        core_linearized *lin = NULL;
        core_err e;
        core_err_clear(&e);
        core_fault_arm(k);
        core_code rc = core_linearized_create(m, NULL, &lin, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        core_linearized_destroy(lin);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            break;
        }
        failed_once = 1;
        T_CHECK_EQ(rc, CORE_E_NOMEM);
        T_CHECK(lin == NULL);
    }
    T_CHECK(failed_once);
    /* and every allocation of the per-speed solve */
    failed_once = 0;
    for (long k = 1; k < 200; k++) {
        double jac[16];
        core_err e;
        core_err_clear(&e);
        core_fault_arm(k);
        core_code rc = core_linearize_pull(m, 5.0, NULL, jac, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            break;
        }
        failed_once = 1;
        T_CHECK_EQ(rc, CORE_E_NOMEM);
    }
    T_CHECK(failed_once);
    core_model_destroy(m);
}
