/* tests/core/test_ucs.c — undamped critical speed map (core/ucs.c) against the closed forms of
 * a rigid rotor on two equal springs (issue 17): a disk of mass m, polar / transverse inertia
 * Jp, Jt midway between two springs k a distance a from it. Bounce (translation, untouched
 * by gyroscopics): Omega^2 = 2k/m; conical forward synchronous: (Jt - Jp) Omega^2 = 2 k a^2,
 * none when Jp >= Jt (the backward conical root 2ka^2/(Jt + Jp) must not be reported).
 * The shaft is massless Euler-Bernoulli of finite stiffness, so the disk sees each spring in
 * series with a cantilever of length a clamped at the disk: k_eff = (1/k + a^3/(3 EI))^-1 in
 * place of k in both closed forms (exact: cubic elements are exact for point loads, and the
 * massless shaft is condensed exactly); the rigid forms are its EI -> infinity limit. A truly
 * rigid shaft (E ~ 1e19) is not used: condensing it loses every digit of k to rounding. */
#include <math.h>
#include <string.h>

#include "core/ucs.h"
#include "tests/t.h"

typedef struct rigid {
    core_section s;
    core_rigid_body disk;
    core_bearing br[2];
    core_unit u;
} rigid;

#define E_SHAFT 2e11
#define D_SHAFT 0.4

static double k_eff(double k, double a)
{
    double EI = E_SHAFT * 3.14159265358979323846 * pow(D_SHAFT, 4) / 64.0;
    return 1.0 / (1.0 / k + a * a * a / (3.0 * EI));
}

/* Massless steel shaft of diameter D_SHAFT, the disk at its middle node. */
static void rigid_init(rigid *r, double a, double m, double jp, double jt)
{
    memset(r, 0, sizeof *r);
    core_section s = {2 * a, D_SHAFT, 0.0, E_SHAFT, 8e10, 0.0, 2};
    r->s = s;
    strcpy(r->disk.name, "disk");
    r->disk.z = a;
    r->disk.mass = m;
    r->disk.jp = jp;
    r->disk.jt = jt;
    strcpy(r->br[0].name, "upper");
    r->br[0].coef.k[0][0] = r->br[0].coef.k[1][1] = 1e9; /* replaced by the map's k */
    r->br[0].coef.c[0][0] = r->br[0].coef.c[1][1] = 1e5;
    strcpy(r->br[1].name, "lower");
    r->br[1].z = 2 * a;
    r->br[1].coef = r->br[0].coef;
    r->br[1].coef.k[0][1] = 3e8; /* cross-coupling: dropped by the map */
    r->u.theory = CORE_THEORY_EULER_BERNOULLI;
    r->u.sections = &r->s;
    r->u.n_sections = 1;
    r->u.bodies = &r->disk;
    r->u.n_bodies = 1;
    r->u.bearings = r->br;
    r->u.n_bearings = 2;
    r->u.damping_stiffness = 1e-4;
}

T_TEST(ucs_rigid_rotor_closed_form)
{
    const double a = 0.8, m = 2000, jp = 300, jt = 900;
    rigid r;
    rigid_init(&r, a, m, jp, jt);
    const double k[3] = {1e7, 1e8, 1e9};
    core_ucs *u = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ucs_create(&r.u, k, 3, 4, &u, &err), CORE_OK);
    if (!u)
        return;
    T_CHECK_EQ(core_ucs_run_range(u, 0, 2, NULL, NULL, &err), CORE_OK);
    T_CHECK_EQ(core_ucs_run_range(u, 2, 3, NULL, NULL, &err), CORE_OK);
    for (size_t i = 0; i < 3; i++) {
        double ke = k_eff(k[i], a);
        double bounce = sqrt(2 * ke / m), conical = sqrt(2 * ke * a * a / (jt - jp));
        T_CHECK(ke < 0.95 * k[i] || i == 0); /* the series shaft matters at the stiff end */
        double lo = fmin(bounce, conical), hi = fmax(bounce, conical);
        T_CHECK_REL(core_ucs_critical(u, i, 0), lo, 1e-9);
        T_CHECK_REL(core_ucs_critical(u, i, 1), hi, 1e-9);
        /* a rigid rotor has no third forward synchronous critical */
        T_CHECK(isnan(core_ucs_critical(u, i, 2)));
        T_CHECK_REL(core_ucs_stiffness(u, i), k[i], 0);
    }
    core_ucs_destroy(u);
}

T_TEST(ucs_no_conical_when_jp_exceeds_jt)
{
    const double a = 0.5, m = 5000, jp = 2000, jt = 1200; /* a flat generator rotor */
    rigid r;
    rigid_init(&r, a, m, jp, jt);
    const double k[2] = {5e8, 2e9};
    core_ucs *u = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ucs_create(&r.u, k, 2, 3, &u, &err), CORE_OK);
    if (!u)
        return;
    T_CHECK_EQ(core_ucs_run_range(u, 0, 2, NULL, NULL, &err), CORE_OK);
    for (size_t i = 0; i < 2; i++) {
        T_CHECK_REL(core_ucs_critical(u, i, 0), sqrt(2 * k_eff(k[i], a) / m), 1e-9);
        /* the backward conical root sqrt(2ka^2/(Jt+Jp)) exists but is not forward */
        T_CHECK(isnan(core_ucs_critical(u, i, 1)));
    }
    core_ucs_destroy(u);
}

T_TEST(ucs_rejects_bad_stiffness)
{
    rigid r;
    rigid_init(&r, 0.5, 100, 1, 2);
    const double k[2] = {1e6, -1};
    core_ucs *u = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ucs_create(&r.u, k, 2, 3, &u, &err), CORE_E_INVALID);
    T_CHECK(u == NULL);
    T_CHECK_STR(err.where, "stiffness");
}

/* Export / import of a stiffness' criticals (api/chunk_blob.c moves ranges between
 * processes): a map whose every stiffness is imported from another's export holds the closed
 * form; a stiffness out of range or another mode count is refused and writes nothing. */
T_TEST(ucs_export_import_stiffness)
{
    const double a = 0.8, m = 2000, jp = 300, jt = 900;
    rigid r;
    rigid_init(&r, a, m, jp, jt);
    const double k[2] = {1e7, 1e9};
    core_ucs *u = NULL, *v = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ucs_create(&r.u, k, 2, 3, &u, &err), CORE_OK);
    T_CHECK_EQ(core_ucs_create(&r.u, k, 2, 3, &v, &err), CORE_OK);
    if (u && v && core_ucs_run_range(u, 0, 2, NULL, NULL, &err) == CORE_OK) {
        T_CHECK(core_ucs_export_stiffness(u, 2) == NULL);
        T_CHECK_EQ(core_ucs_import_stiffness(v, 2, core_ucs_export_stiffness(u, 0), 3, &err),
                   CORE_E_DIM);
        T_CHECK_EQ(core_ucs_import_stiffness(v, 0, core_ucs_export_stiffness(u, 0), 2, NULL),
                   CORE_E_DIM);
        T_CHECK(isnan(core_ucs_critical(v, 0, 0))); /* untouched: NaN until solved */
        for (size_t i = 0; i < 2; i++)
            T_CHECK_EQ(core_ucs_import_stiffness(v, i, core_ucs_export_stiffness(u, i), 3, NULL),
                       CORE_OK);
        for (size_t i = 0; i < 2; i++) {
            double ke = k_eff(k[i], a);
            double bounce = sqrt(2 * ke / m), conical = sqrt(2 * ke * a * a / (jt - jp));
            T_CHECK_REL(core_ucs_critical(v, i, 0), fmin(bounce, conical), 1e-9);
            T_CHECK_REL(core_ucs_critical(v, i, 1), fmax(bounce, conical), 1e-9);
            T_CHECK(isnan(core_ucs_critical(v, i, 2)));
        }
    }
    core_ucs_destroy(v);
    core_ucs_destroy(u);
}
