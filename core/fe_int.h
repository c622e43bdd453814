/* core/fe_int.h — private to core/fe*.c: shaft element matrices (MODEL §2).
 *
 * Element DOFs are the two nodes' [x, y, rx, ry] (core_dof order), 8 x 8 column-major.
 * Slopes dx/dz = ry, dy/dz = -rx (Friswell et al. 2010 ch. 5: (u, v, theta, psi)). */
#ifndef CORE_FE_INT_H
#define CORE_FE_INT_H

#include "core/unit.h"

enum { CORE_FE_ELEM_DOF = 8, CORE_FE_ELEM_SIZE = 64 };

/* Section properties derived from a core_section (SI). */
typedef struct core_fe_section_props {
    double area;    /* A, m^2 */
    double inertia; /* I, diametral second moment of area, m^4 */
    double polar;   /* Ip = 2 I, polar second moment of area, m^4 */
    double kappa;   /* shear coefficient (Cowper, hollow circle) */
} core_fe_section_props;

/* Cowper's shear coefficient of a hollow circular section, nu Poisson's ratio, r = ID/OD:
 * 6 (1+nu)(1+r^2)^2 / ((7+6 nu)(1+r^2)^2 + (20+12 nu) r^2) (MODEL §2). */
double core_fe_cowper_kappa(double nu, double r);

/* A, I, Ip and kappa (nu = E / (2 G) - 1) of section s. */
void core_fe_section_props_of(const core_section *s, core_fe_section_props *out);

/* Shear parameter Phi = 12 E I / (kappa G A L^2) of an element of length len (m) cut from s;
 * 0 for Euler-Bernoulli. */
double core_fe_shear_phi(const core_section *s, double len, core_theory theory);

/* Options of core_fe_shaft_element (bit set; 0 = consistent mass with rotary inertia and
 * gyroscopics). */
enum {
    CORE_FE_NO_ROTARY = 1, /* no rho I rotary inertia and no gyroscopic matrix */
    CORE_FE_LUMPED = 2     /* lumped instead of consistent mass (and gyroscopics) */
};

/* The options bit set of unit u's shaft (u->no_rotary_inertia, u->shaft_mass). */
unsigned core_fe_shaft_opts(const core_unit *u);

/* Element matrices of a uniform shaft element of length len (m) with the material and
 * cross-section of s (Nelson 1980; Friswell et al. 2010 eqs. 5.x): ke stiffness (with shear
 * parameter Phi), me consistent mass incl. rotary inertia, ge gyroscopic (from rho Ip, per
 * unit spin, skew-symmetric; sign as the rigid body's Jp [[0, 1], [-1, 0]] on (rx, ry)).
 * opts (CORE_FE_*): CORE_FE_NO_ROTARY drops the rotary inertia from me and makes ge zero;
 * CORE_FE_LUMPED makes me diagonal, rho A L / 2 on each node's x, y (plus rho I L / 2 on its
 * rx, ry unless CORE_FE_NO_ROTARY) and ge the rigid body's form with rho Ip L / 2 per node.
 * ke does not depend on opts. Each output (8 x 8 column-major) is overwritten; any may be
 * NULL. */
void core_fe_shaft_element(const core_section *s,
                           double len,
                           core_theory theory,
                           unsigned opts,
                           double *ke,
                           double *me,
                           double *ge);

#endif
