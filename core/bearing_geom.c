/* core/bearing_geom.c — geometry + load -> coefficients at a speed (core/bearing_geom.h). */
#include "core/bearing_geom.h"

#include <math.h>
#include <string.h>

#include "core/mem.h"

#define GEOM_PI      3.14159265358979323846
#define SHORT_NTHETA 72 /* intervals of the Ocvirk pressure grid (5 deg) */
#define SHORT_NZ     10 /* intervals over the full length */

struct core_bearing_eval {
    core_bearing_geom g;
    core_bearing_plain_ws *plain;
    core_bearing_tilt_ws *tilt;
    int have; /* a successful solve: last is valid */
    core_bearing_result last;
};

void core_bearing_geom_load(const core_bearing_geom *g, double omega, double load[2])
{
    double f = g->load_force;
    if (g->load_exponent != 0.0 && g->load_ref_speed > 0.0)
        f *= pow(omega / g->load_ref_speed, g->load_exponent);
    load[0] = f * cos(g->load_direction);
    load[1] = f * sin(g->load_direction);
}

core_bearing_eval *
core_bearing_eval_create(const core_bearing_geom *g, const core_bearing_opts *opts, core_err *err)
{
    if (!g || !(isfinite(g->min_speed) && g->min_speed > 0) || !isfinite(g->load_force) ||
        g->load_force < 0 || !isfinite(g->load_direction) || !isfinite(g->load_exponent) ||
        (g->load_exponent != 0.0 && !(isfinite(g->load_ref_speed) && g->load_ref_speed > 0))) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "A bearing geometry needs min_speed > 0, a finite load >= 0 and, with a "
                     "speed exponent, a reference speed > 0.");
        return NULL;
    }
    if (g->kind != CORE_BEARING_KIND_PLAIN && g->kind != CORE_BEARING_KIND_TILT) {
        core_err_set(err, CORE_E_INVALID, __func__, "Unknown bearing kind %d.", (int)g->kind);
        return NULL;
    }
    core_bearing_eval *ev = core_calloc(1, sizeof *ev);
    if (!ev) {
        core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory for a bearing evaluator.");
        return NULL;
    }
    ev->g = *g;
    if (g->kind == CORE_BEARING_KIND_PLAIN)
        ev->plain = core_bearing_plain_ws_create(&g->plain, opts, err);
    else
        ev->tilt = core_bearing_tilt_ws_create(&g->tilt, opts, err);
    if (!ev->plain && !ev->tilt) {
        core_free(ev);
        return NULL;
    }
    return ev;
}

void core_bearing_eval_destroy(core_bearing_eval *ev)
{
    if (!ev)
        return;
    core_bearing_plain_ws_destroy(ev->plain);
    core_bearing_tilt_ws_destroy(ev->tilt);
    core_free(ev);
}

core_code core_bearing_eval_solve(core_bearing_eval *ev,
                                  double omega,
                                  int added_mass,
                                  core_bearing_result *out,
                                  int *clamped,
                                  core_err *err)
{
    if (!ev || !out)
        return core_err_set(err, CORE_E_INVALID, __func__, "No evaluator or output.");
    if (!isfinite(omega) || omega < 0)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "The speed must be finite and >= 0 (got %g rad/s).", omega);
    int low = omega < ev->g.min_speed;
    double w = low ? ev->g.min_speed : omega;
    if (clamped)
        *clamped = low;
    double load[2];
    core_bearing_geom_load(&ev->g, w, load);
    core_code rc;
    ev->have = 0;
    if (ev->plain) {
        rc = core_bearing_plain_solve(ev->plain, w, load, out, err);
    } else {
        rc = core_bearing_tilt_solve(ev->tilt, w, load, out, err);
        if (rc == CORE_OK && added_mass) {
            /* default frequency set {0.5 .. 1.5} x spin; coef.omega stays the spin */
            rc = core_bearing_tilt_fit(ev->tilt, 0, NULL, &out->coef, err);
        }
    }
    if (rc != CORE_OK)
        return rc;
    out->omega = w;
    ev->last = *out;
    ev->have = 1;
    return CORE_OK;
}

size_t core_bearing_eval_n_films(const core_bearing_eval *ev)
{
    if (!ev)
        return 0;
    if (ev->tilt)
        return ev->g.tilt.pads;
    size_t n = core_bearing_plain_n_films(ev->plain);
    return n ? n : 1;
}

/* Ocvirk's short-bearing pressure on a full-circle grid (see the header). */
static core_code short_pressure(const core_bearing_eval *ev,
                                double *out,
                                size_t ld,
                                size_t *n_theta_nodes,
                                size_t *n_z_nodes,
                                double *theta0,
                                double *arc,
                                core_err *err)
{
    size_t nt = SHORT_NTHETA + 1, nz = SHORT_NZ + 1;
    if (n_theta_nodes)
        *n_theta_nodes = nt;
    if (n_z_nodes)
        *n_z_nodes = nz;
    if (theta0)
        *theta0 = 0;
    if (arc)
        *arc = 2 * GEOM_PI;
    if (!out)
        return CORE_OK;
    if (ld < nt)
        return core_err_set(err, CORE_E_DIM, __func__, "ld %zu < %zu", ld, nt);
    const core_plain_geom *p = &ev->g.plain;
    const core_bearing_result *r = &ev->last;
    double L = p->length, c = p->clearance;
    for (size_t j = 0; j < nz; j++) {
        double z = -0.5 * L + L * (double)j / (double)SHORT_NZ;
        double axial = 0.25 * L * L - z * z;
        if (j == 0 || j + 1 == nz)
            axial = 0; /* exactly zero at the ends */
        for (size_t i = 0; i < nt; i++) {
            double th = 2 * GEOM_PI * (double)i / (double)SHORT_NTHETA;
            double h = c - r->ex * cos(th) - r->ey * sin(th);
            double dh = r->ex * sin(th) - r->ey * cos(th);
            double v = 3 * p->viscosity * r->omega * axial * (-dh) / (h * h * h);
            out[i + j * ld] = v > 0 ? v : 0;
        }
    }
    return CORE_OK;
}

core_code core_bearing_eval_pressure(const core_bearing_eval *ev,
                                     size_t f,
                                     double *out,
                                     size_t ld,
                                     size_t *n_theta_nodes,
                                     size_t *n_z_nodes,
                                     double *theta0,
                                     double *arc,
                                     core_err *err)
{
    if (!ev || !ev->have)
        return core_err_set(err, CORE_E_INVALID, __func__, "No solution to take a pressure from.");
    if (f >= core_bearing_eval_n_films(ev))
        return core_err_set(err, CORE_E_INVALID, __func__, "Film %zu does not exist.", f);
    if (ev->tilt)
        return core_bearing_tilt_pressure(ev->tilt, f, out, ld, n_theta_nodes, n_z_nodes, theta0,
                                          arc, err);
    if (ev->g.plain.model == CORE_PLAIN_SHORT)
        return short_pressure(ev, out, ld, n_theta_nodes, n_z_nodes, theta0, arc, err);
    return core_bearing_plain_pressure(ev->plain, f, out, ld, n_theta_nodes, n_z_nodes, theta0, arc,
                                       err);
}
