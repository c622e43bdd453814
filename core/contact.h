/* core/contact.h — turbine runner against the discharge ring: normal contact with Coulomb
 * friction (MODEL §6, F 1-4, T 17-20).
 *
 * With the turbine node at (x, y), r = sqrt(x^2 + y^2), clearance delta, contact stiffness kC,
 * friction coefficient mu and runner radius R spinning at omega, the slip speed of the contact
 * point is vc = R omega + (x y' - y x') / r and, for r >= delta,
 *   fCx = -kC (1 - delta / r) (x - mu y s(vc)),   fCy = -kC (1 - delta / r) (y + mu x s(vc)),
 * else 0: normal force kC (r - delta) towards the ring centre, friction mu times it opposing
 * the slip. s is the sign function; it is discontinuous at vc = 0 (stick), so it is replaced
 * by the smoothed sign s(v) = v / sqrt(v^2 + vs^2) with a slip scale vs (m/s, documented
 * default CORE_CONTACT_SLIP_SCALE_DEFAULT); vs = 0 selects the exact sign (s(0) = 0). While the
 * runner surface speed R omega dominates the whirl term (any forward whirl, and backward whirl
 * slower than R omega / r times the spin), |vc| >> vs and the smoothing changes nothing; only
 * rolling without slip (dry-friction backward whirl) feels it. The force is continuous in
 * (x, y) at r = delta (it vanishes there) but has a kink; integrators locate r = delta as an
 * event (core/ode.h) so that no step straddles contact onset or exit.
 *
 * The reported contact force is the magnitude sqrt(fCx^2 + fCy^2) = kC (r - delta)
 * sqrt(1 + mu^2 s^2) (F 11). Pure functions, no state. */
#ifndef CORE_CONTACT_H
#define CORE_CONTACT_H

#include "core/err.h"
#include "core/unit.h"

#define CORE_CONTACT_SLIP_SCALE_DEFAULT 1e-3 /* m/s, smoothed-sign slip scale vs */

typedef struct core_contact {
    double radius;     /* R, m, >= 0 */
    double clearance;  /* delta, m, > 0 */
    double stiffness;  /* kC, N/m, >= 0 */
    double friction;   /* mu, >= 0 */
    double slip_scale; /* vs, m/s, >= 0 (0: exact sign) */
} core_contact;

/* One evaluation. */
typedef struct core_contact_force_out {
    double fx, fy;    /* force on the turbine node, N */
    double r;         /* orbit radius, m */
    double vc;        /* slip speed, m/s (R omega when r = 0) */
    double normal;    /* kC (r - delta) when in contact, else 0, N */
    double magnitude; /* sqrt(fx^2 + fy^2), N */
    double whirl;     /* x y' - y x', m^2/s: > 0 forward, < 0 backward whirl */
    int in_contact;   /* r >= delta */
} core_contact_force_out;

/* Contact data from a unit's turbine (radius, clearance, contact_stiffness, friction) and the
 * slip scale vs (m/s; < 0 selects the default). Returns CORE_OK or CORE_E_INVALID (clearance
 * <= 0, negative or non-finite stiffness, friction, radius, slip scale). */
core_code core_contact_from_turbine(const core_turbine *t,
                                    double slip_scale,
                                    core_contact *out,
                                    core_err *err);

/* Smoothed sign v / sqrt(v^2 + vs^2); exact sign (0 at 0) for vs = 0. */
double core_contact_sign(double v, double vs);

/* Contact force at turbine state (x, y) m, (vx, vy) m/s and spin omega rad/s into *out. */
void core_contact_force(const core_contact *c,
                        double omega,
                        double x,
                        double y,
                        double vx,
                        double vy,
                        core_contact_force_out *out);

#endif
