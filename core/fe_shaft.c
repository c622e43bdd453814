/* core/fe_shaft.c — Timoshenko / Euler-Bernoulli shaft element (MODEL §2).
 *
 * The planar beam matrices below are those of Friswell et al. (2010) §5.4 (Timoshenko with
 * shear parameter Phi; Phi = 0 gives Euler-Bernoulli with rotary inertia) for the planar DOFs
 * [w1, t1, w2, t2] with t the section rotation (= dw/dz without shear). The x-z plane uses
 * (x, ry) with t = ry; the y-z plane uses (y, rx) with t = -rx, which flips the sign of every
 * entry coupling a translation with a rotation in that plane. */
#include "core/const.h"
#include "core/fe_int.h"

#include <math.h>
#include <string.h>

/* Local element DOF of planar index p in the x-z plane ([x1, ry1, x2, ry2]) and in the
 * y-z plane ([y1, rx1, y2, rx2]), with the sign of the planar rotation in the y-z plane. */
static const int plane_x[4] = {0, 3, 4, 7};
static const int plane_y[4] = {1, 2, 5, 6};
static const double sign_y[4] = {1.0, -1.0, 1.0, -1.0};

double core_fe_cowper_kappa(double nu, double r)
{
    double r2 = r * r;
    double q = (1.0 + r2) * (1.0 + r2);
    return 6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * r2);
}

void core_fe_section_props_of(const core_section *s, core_fe_section_props *out)
{
    double od = s->outer_diameter, id = s->inner_diameter;
    out->area = CORE_PI * (od * od - id * id) / 4.0;
    out->inertia = CORE_PI * (od * od * od * od - id * id * id * id) / 64.0;
    out->polar = 2.0 * out->inertia;
    out->kappa = core_fe_cowper_kappa(s->E / (2.0 * s->G) - 1.0, id / od);
}

double core_fe_shear_phi(const core_section *s, double len, core_theory theory)
{
    if (theory == CORE_THEORY_EULER_BERNOULLI)
        return 0.0;
    core_fe_section_props p;
    core_fe_section_props_of(s, &p);
    return 12.0 * s->E * p.inertia / (p.kappa * s->G * p.area * len * len);
}

/* Scatter a symmetric planar 4 x 4 (row-major pl[i][j]) into both planes of the 8 x 8 el. */
static void scatter_planes(const double pl[4][4], double *el)
{
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            el[plane_x[i] + CORE_FE_ELEM_DOF * plane_x[j]] += pl[i][j];
            el[plane_y[i] + CORE_FE_ELEM_DOF * plane_y[j]] += sign_y[i] * sign_y[j] * pl[i][j];
        }
    }
}

unsigned core_fe_shaft_opts(const core_unit *u)
{
    return (u->no_rotary_inertia ? CORE_FE_NO_ROTARY : 0u) |
           (u->shaft_mass == CORE_MASS_LUMPED ? CORE_FE_LUMPED : 0u);
}

/* Lumped mass and gyroscopics: half of the element on each node (local DOFs [x, y, rx, ry]
 * per node); the gyroscopic block is the rigid body's Jp [[0, 1], [-1, 0]] on (rx, ry). */
static void
lumped(const core_fe_section_props *p, double rho, double L, unsigned opts, double *me, double *ge)
{
    int rot = !(opts & CORE_FE_NO_ROTARY);
    double mt = 0.5 * rho * p->area * L, jt = rot ? 0.5 * rho * p->inertia * L : 0.0;
    double jp = rot ? 0.5 * rho * p->polar * L : 0.0;
    if (me)
        memset(me, 0, sizeof(double) * CORE_FE_ELEM_SIZE);
    if (ge)
        memset(ge, 0, sizeof(double) * CORE_FE_ELEM_SIZE);
    for (int nd = 0; nd < 2; nd++) {
        int b = 4 * nd;
        if (me) {
            me[(b + 0) * (CORE_FE_ELEM_DOF + 1)] = mt;
            me[(b + 1) * (CORE_FE_ELEM_DOF + 1)] = mt;
            me[(b + 2) * (CORE_FE_ELEM_DOF + 1)] = jt;
            me[(b + 3) * (CORE_FE_ELEM_DOF + 1)] = jt;
        }
        if (ge) {
            ge[(b + 2) + CORE_FE_ELEM_DOF * (b + 3)] = jp;
            ge[(b + 3) + CORE_FE_ELEM_DOF * (b + 2)] = -jp;
        }
    }
}

void core_fe_shaft_element(const core_section *s,
                           double len,
                           core_theory theory,
                           unsigned opts,
                           double *ke,
                           double *me,
                           double *ge)
{
    core_fe_section_props p;
    core_fe_section_props_of(s, &p);
    double phi = core_fe_shear_phi(s, len, theory);
    double L = len, L2 = len * len;

    /* Planar rotary inertia rho I / (30 (1+Phi)^2 L) [...]; the gyroscopic matrix is built
     * from the same rotation shape functions, so it needs it too (both 0 without rotary
     * inertia). */
    double fr = (opts & CORE_FE_NO_ROTARY)
                    ? 0.0
                    : s->rho * p.inertia / (30.0 * (1.0 + phi) * (1.0 + phi) * L);
    double r1 = 36.0, r2 = 3.0 - 15.0 * phi, r3 = 4.0 + 5.0 * phi + 10.0 * phi * phi;
    double r4 = 1.0 + 5.0 * phi - 5.0 * phi * phi;
    double mr[4][4] = {{r1, r2 * L, -r1, r2 * L},
                       {r2 * L, r3 * L2, -r2 * L, -r4 * L2},
                       {-r1, -r2 * L, r1, -r2 * L},
                       {r2 * L, -r4 * L2, -r2 * L, r3 * L2}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            mr[i][j] *= fr;

    if (ke) {
        double fk = s->E * p.inertia / ((1.0 + phi) * L * L2);
        double k[4][4] = {{12.0, 6.0 * L, -12.0, 6.0 * L},
                          {6.0 * L, (4.0 + phi) * L2, -6.0 * L, (2.0 - phi) * L2},
                          {-12.0, -6.0 * L, 12.0, -6.0 * L},
                          {6.0 * L, (2.0 - phi) * L2, -6.0 * L, (4.0 + phi) * L2}};
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                k[i][j] *= fk;
        memset(ke, 0, sizeof(double) * CORE_FE_ELEM_SIZE);
        scatter_planes(k, ke);
    }
    if (opts & CORE_FE_LUMPED) {
        lumped(&p, s->rho, L, opts, me, ge);
        return;
    }
    if (me) {
        double ft = s->rho * p.area * L / (840.0 * (1.0 + phi) * (1.0 + phi));
        double m1 = 312.0 + 588.0 * phi + 280.0 * phi * phi;
        double m2 = 44.0 + 77.0 * phi + 35.0 * phi * phi;
        double m3 = 108.0 + 252.0 * phi + 140.0 * phi * phi;
        double m4 = 26.0 + 63.0 * phi + 35.0 * phi * phi;
        double m5 = 8.0 + 14.0 * phi + 7.0 * phi * phi;
        double m6 = 6.0 + 14.0 * phi + 7.0 * phi * phi;
        double mt[4][4] = {{m1, m2 * L, m3, -m4 * L},
                           {m2 * L, m5 * L2, m4 * L, -m6 * L2},
                           {m3, m4 * L, m1, -m2 * L},
                           {-m4 * L, -m6 * L2, -m2 * L, m5 * L2}};
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                mt[i][j] = mt[i][j] * ft + mr[i][j];
        memset(me, 0, sizeof(double) * CORE_FE_ELEM_SIZE);
        scatter_planes(mt, me);
    }
    if (ge) {
        /* G = int rho Ip (Rx^T Ry - Ry^T Rx) dz with rx = Rx q, ry = Ry q the section
         * rotations, the continuous form of the rigid body's Jp [[0, 1], [-1, 0]]. ry is the
         * x-plane rotation, rx = -(y-plane rotation): entry (x-plane i, y-plane j) is
         * +(Ip / I) sign_y[j] mr[i][j]. */
        double ratio = p.inertia > 0.0 ? p.polar / p.inertia : 0.0;
        memset(ge, 0, sizeof(double) * CORE_FE_ELEM_SIZE);
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) {
                double g = ratio * sign_y[j] * mr[i][j];
                ge[plane_x[i] + CORE_FE_ELEM_DOF * plane_y[j]] += g;
                ge[plane_y[j] + CORE_FE_ELEM_DOF * plane_x[i]] -= g;
            }
        }
    }
}
