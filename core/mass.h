/* core/mass.h — mass properties of a unit's rotor: total mass and weight, axial centre of
 * gravity, polar and transverse moments of inertia, from the shaft sections (hollow cylinders)
 * and the rigid bodies. What a designer checks first against the drawing, and the weight the
 * thrust bearing carries. Bearing added masses and support masses are not rotor mass. */
#ifndef CORE_MASS_H
#define CORE_MASS_H

#include <stddef.h>

#include "core/err.h"
#include "core/unit.h"

typedef struct core_mass_props {
    double mass;       /* kg: shaft + rigid bodies */
    double shaft_mass; /* kg */
    double body_mass;  /* kg: the rigid bodies */
    double weight;     /* N: mass * CORE_G0 */
    double z_cg;       /* m, axial centre of gravity (z from the shaft top, down) */
    double jp;         /* kg m^2, polar moment about the shaft axis */
    double jt_cg;      /* kg m^2, transverse moment about an axis through the centre of gravity */
} core_mass_props;

/* Mass properties of u. A section of length L, diameters D > d, density rho is a hollow
 * cylinder: m = rho pi (D^2 - d^2) L / 4, Jp = m (D^2 + d^2) / 8, transverse about its own
 * centre m ((D^2 + d^2) / 16 + L^2 / 12); a rigid body adds m, Jp, and Jt about its node
 * (parallel axes to the CG). CORE_E_INVALID when the rotor has no mass (no CG), or for a
 * non-finite input. */
core_code core_mass_properties(const core_unit *u, core_mass_props *out, core_err *err);

/* Mass of section i of u and its axial extent [z0, z1] (sections top to bottom from z = 0). */
double core_mass_section(const core_unit *u, size_t i, double *z0, double *z1);

#endif
