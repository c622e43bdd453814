/* core/const.h — the one home of mathematical and physical constants (issue 13: pi was
 * defined 22 times under 15 names). Unit conversions that involve rpm, degrees or hertz stay in
 * api/units.h (STYLE U1): core works in SI only. */
#ifndef CORE_CONST_H
#define CORE_CONST_H

#define CORE_PI 3.14159265358979323846

/* Vacuum permeability mu0 = 4 pi 1e-7 H/m (the pre-2019 SI value; MODEL §5's magnetic pull). */
#define CORE_MU0 (4.0e-7 * CORE_PI)

/* Standard acceleration of gravity, m/s^2 (CGPM 1901; the weight of a mass). */
#define CORE_G0 9.80665

#endif
