/* api/units.c — unit conversions at the JSON edge (see api/units.h). */
#include "api/units.h"

double api_rpm_to_rad_s(double rpm)
{
    return rpm * (2.0 * CORE_PI / 60.0);
}

double api_rad_s_to_rpm(double omega)
{
    return omega * (60.0 / (2.0 * CORE_PI));
}

double api_deg_to_rad(double deg)
{
    return deg * (CORE_PI / 180.0);
}

double api_rad_to_deg(double rad)
{
    return rad * (180.0 / CORE_PI);
}

double api_rad_s_to_hz(double omega)
{
    return omega / (2.0 * CORE_PI);
}

double api_hz_to_rad_s(double hz)
{
    return hz * (2.0 * CORE_PI);
}

double api_hz_to_rpm(double hz)
{
    return hz * 60.0;
}

double api_rpm_to_hz(double rpm)
{
    return rpm / 60.0;
}
