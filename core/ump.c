/* core/ump.c — linear unbalanced magnetic pull (MODEL §5). */
#include "core/ump.h"
#include "core/const.h"

double core_ump_ke(double ss, double rs, double h, double pole_pairs, double air_gap)
{
    return CORE_MU0 * CORE_PI * ss * ss * rs * rs * rs * h /
           (2.0 * pole_pairs * pole_pairs * air_gap * air_gap * air_gap);
}

double core_ump_gamma(double rim_height, double rim_offset)
{
    /* The closed form of the mean of xi^2; it stays finite for h = 0 (point pull). */
    return rim_height * rim_height / 12.0 + rim_offset * rim_offset;
}

void core_ump_linear_km(
    double k_radial, double k_tangential, double rim_height, double rim_offset, double km[16])
{
    double kr = k_radial, kt = k_tangential, l = rim_offset;
    double g = core_ump_gamma(rim_height, rim_offset);
    /* Row-major as MODEL §5 prints it, stored column-major. */
    const double rows[4][4] = {{kr, kt, -l * kt, l * kr},
                               {-kt, kr, -l * kr, -l * kt},
                               {l * kt, -l * kr, g * kr, g * kt},
                               {l * kr, l * kt, -g * kt, g * kr}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            km[i + 4 * j] = rows[i][j];
}
