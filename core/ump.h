/* core/ump.h — generator unbalanced magnetic pull, linear part (MODEL §5; T 10, T 14,
 * B 7-12, E 12-16). */
#ifndef CORE_UMP_H
#define CORE_UMP_H

/* Linear magnetic stiffness of the whole rim from machine data (T 10, MODEL §5):
 * ke = mu0 pi Ss^2 Rs^3 h / (2 p^2 dR^3), N/m. ss stator linear current density (A/m),
 * rs stator bore radius (m), h rim height (m), pole_pairs p (> 0), air_gap dR mean air gap
 * (m, > 0). Pure function; the caller validates the inputs (NaN or inf out for bad ones). */
double core_ump_ke(double ss, double rs, double h, double pole_pairs, double air_gap);

/* Gamma = ((h/2 + l)^3 + (h/2 - l)^3) / (3 h) = h^2/12 + l^2 (m^2): the mean of xi^2 over the
 * rim xi in [l - h/2, l + h/2]; l^2 for h = 0 (point pull at xi = l). */
double core_ump_gamma(double rim_height, double rim_offset);

/* The 4 x 4 linear pull stiffness K_M on the hub DOFs [x, y, rx, ry] (MODEL §5), generalized
 * force f = K_M q, written column-major into km[16] (km[i + 4 j] = K_M(i, j)):
 *   [[ kR,    kT,   -l kT,  l kR ],
 *    [ -kT,   kR,   -l kR, -l kT ],
 *    [ l kT, -l kR,  G kR,  G kT ],
 *    [ l kR,  l kT, -G kT,  G kR ]],  G = core_ump_gamma(h, l).
 * k_radial kR, k_tangential kT in N/m; rim_height h, rim_offset l in m (l > 0: rim centre
 * below the hub). It enters the equation of motion as K - K_M. */
void core_ump_linear_km(
    double k_radial, double k_tangential, double rim_height, double rim_offset, double km[16]);

#endif
