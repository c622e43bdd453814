/* api/units.h — the only place where rpm, degrees and hertz meet SI (STYLE U1).
 * JSON carries *_rpm, *_deg, *_hz; core and api structs carry rad/s and rad. */
#ifndef API_UNITS_H
#define API_UNITS_H

#include "core/const.h"

/* pi is CORE_PI (core/const.h); this alias only serves api/plot*.c until they use it. */
#define API_PI CORE_PI

/* Rotational speed: rev/min -> rad/s (x 2 pi / 60) and back. */
double api_rpm_to_rad_s(double rpm);
double api_rad_s_to_rpm(double omega);

/* Angle: degrees -> radians (x pi / 180) and back. */
double api_deg_to_rad(double deg);
double api_rad_to_deg(double rad);

/* Frequency: angular frequency rad/s -> Hz (/ 2 pi) and back; Hz -> rev/min (x 60) and
 * back. */
double api_rad_s_to_hz(double omega);
double api_hz_to_rad_s(double hz);
double api_hz_to_rpm(double hz);
double api_rpm_to_hz(double rpm);

#endif
