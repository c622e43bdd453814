/* core/measure.c — bearing and shaft loads from strain (see core/measure.h). */
#include "core/measure.h"
#include "core/const.h"

#include <math.h>

static core_code check_finite(
    const double *x, size_t n, const char *where, const char *what, size_t idx, core_err *err)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return core_err_set(err, CORE_E_NONFINITE, where, "%s %zu: sample %zu is not finite",
                                what, idx, i);
    return CORE_OK;
}

core_code core_measure_preload(
    const double *ref_strain, const double *ref_temp, size_t n, double *offset, core_err *err)
{
    if (!ref_strain || !offset)
        return core_err_set(err, CORE_E_INVALID, __func__, "reference record needed");
    if (n == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "reference record is empty");
    double s = 0.0;
    for (size_t i = 0; i < n; i++) {
        double v = ref_strain[i] - (ref_temp ? ref_temp[i] : 0.0);
        if (!isfinite(v))
            return core_err_set(err, CORE_E_NONFINITE, __func__,
                                "reference sample %zu is not finite", i);
        s += v;
    }
    *offset = s / (double)n;
    return CORE_OK;
}

/* sign -1 with inclination projection: spokes; +1 without: load cells. */
static core_code gauge_load(const char *where,
                            const core_gauge *g,
                            size_t n_g,
                            size_t n_s,
                            double *fx,
                            double *fy,
                            int spoke,
                            core_err *err)
{
    if (!g || !fx || !fy)
        return core_err_set(err, CORE_E_INVALID, where, "gauges and output arrays needed");
    if (n_g == 0 || n_s == 0)
        return core_err_set(err, CORE_E_DIM, where, "need at least one gauge and one sample");
    for (size_t i = 0; i < n_g; i++) {
        if (!g[i].strain)
            return core_err_set(err, CORE_E_INVALID, where, "gauge %zu has no samples", i);
        if (!isfinite(g[i].gain) || !isfinite(g[i].angle) || !isfinite(g[i].offset) ||
            (spoke && !isfinite(g[i].inclination)))
            return core_err_set(err, CORE_E_INVALID, where,
                                "gauge %zu: gain, angle, inclination and offset must be finite", i);
        core_code rc = check_finite(g[i].strain, n_s, where, "gauge", i, err);
        if (rc == CORE_OK && g[i].temp_strain)
            rc = check_finite(g[i].temp_strain, n_s, where, "temperature gauge of", i, err);
        if (rc != CORE_OK)
            return rc;
    }
    for (size_t t = 0; t < n_s; t++) {
        fx[t] = 0.0;
        fy[t] = 0.0;
    }
    for (size_t i = 0; i < n_g; i++) {
        double w = spoke ? -g[i].gain * cos(g[i].inclination) : g[i].gain;
        double cx = w * cos(g[i].angle), cy = w * sin(g[i].angle);
        const double *e = g[i].strain, *et = g[i].temp_strain;
        for (size_t t = 0; t < n_s; t++) {
            double ef = e[t] - (et ? et[t] : 0.0) - g[i].offset;
            fx[t] += cx * ef;
            fy[t] += cy * ef;
        }
    }
    return CORE_OK;
}

core_code core_measure_spoke_load(
    const core_gauge *g, size_t n_gauges, size_t n_samples, double *fx, double *fy, core_err *err)
{
    return gauge_load(__func__, g, n_gauges, n_samples, fx, fy, 1, err);
}

core_code core_measure_cell_load(
    const core_gauge *g, size_t n_gauges, size_t n_samples, double *fx, double *fy, core_err *err)
{
    return gauge_load(__func__, g, n_gauges, n_samples, fx, fy, 0, err);
}

core_code core_measure_shaft_loads(const core_shaft_section *sec,
                                   size_t n,
                                   const double *eps_ax,
                                   const double *eps_v,
                                   const double *eps_bx,
                                   const double *eps_by,
                                   double omega,
                                   core_shaft_loads *out,
                                   core_err *err)
{
    if (!sec || !out)
        return core_err_set(err, CORE_E_INVALID, __func__, "section and output needed");
    double ro = sec->r_outer, ri = sec->r_inner, e = sec->e, nu = sec->nu;
    if (!(isfinite(ro) && isfinite(ri) && isfinite(e) && isfinite(nu) && ro > 0.0 && ri >= 0.0 &&
          ri < ro && e > 0.0 && nu > -1.0 && nu < 0.5))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "need 0 <= inner radius < outer radius, E > 0, -1 < nu < 0.5");
    if (!isfinite(omega))
        return core_err_set(err, CORE_E_INVALID, __func__, "speed must be finite");
    if (n == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "no samples");
    const double *in[4] = {eps_ax, eps_v, eps_bx, eps_by};
    static const char *const names[4] = {"axial", "torsion", "bending x", "bending y"};
    for (size_t c = 0; c < 4; c++) {
        if (!in[c])
            continue;
        for (size_t i = 0; i < n; i++)
            if (!isfinite(in[c][i]))
                return core_err_set(err, CORE_E_NONFINITE, __func__,
                                    "%s strain sample %zu is not finite", names[c], i);
    }
    double a = CORE_PI * (ro * ro - ri * ri);
    double q = CORE_PI * (ro * ro * ro * ro - ri * ri * ri * ri); /* 2 J = 4 I */
    double c_ax = e * a, c_v = e * q / (2.0 * ro * (1.0 + nu)), c_b = e * q / (4.0 * ro);
    double c_over_i = ro / (q / 4.0);
    for (size_t i = 0; i < n; i++) {
        if (eps_ax && out->f_axial)
            out->f_axial[i] = c_ax * eps_ax[i];
        double mv = eps_v ? c_v * eps_v[i] : 0.0;
        if (eps_v && out->m_torsion)
            out->m_torsion[i] = mv;
        if (eps_v && out->power)
            out->power[i] = mv * omega;
        double mbx = eps_bx ? c_b * eps_bx[i] : 0.0, mby = eps_by ? c_b * eps_by[i] : 0.0;
        if (eps_bx && out->m_bend_x)
            out->m_bend_x[i] = mbx;
        if (eps_by && out->m_bend_y)
            out->m_bend_y[i] = mby;
        if (eps_bx && eps_by && out->sigma_bend)
            out->sigma_bend[i] = c_over_i * hypot(mbx, mby);
    }
    return CORE_OK;
}

core_code core_measure_load_stats(
    const double *fx, const double *fy, size_t n, core_load_stats *out, core_err *err)
{
    if (!fx || !fy || !out)
        return core_err_set(err, CORE_E_INVALID, __func__, "load record and output needed");
    if (n < 2)
        return core_err_set(err, CORE_E_DIM, __func__, "need at least 2 samples");
    core_code rc = check_finite(fx, n, __func__, "fx channel", 0, err);
    if (rc == CORE_OK)
        rc = check_finite(fy, n, __func__, "fy channel", 1, err);
    if (rc != CORE_OK)
        return rc;
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; i++) {
        mx += fx[i];
        my += fy[i];
    }
    mx /= (double)n;
    my /= (double)n;
    /* Two-pass variance: no cancellation when the static load dwarfs the dynamic one. */
    double vx = 0.0, vy = 0.0;
    for (size_t i = 0; i < n; i++) {
        vx += (fx[i] - mx) * (fx[i] - mx);
        vy += (fy[i] - my) * (fy[i] - my);
    }
    out->mean_x = mx;
    out->mean_y = my;
    out->std_x = sqrt(vx / (double)(n - 1));
    out->std_y = sqrt(vy / (double)(n - 1));
    out->mean_magnitude = hypot(mx, my);
    out->mean_direction = atan2(my, mx);
    return CORE_OK;
}
