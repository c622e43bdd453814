/* core/bearing_plain.c — plain journal bearing, short (Ocvirk) and finite (FD Reynolds). */
#include "core/bearing_plain.h"

#include <math.h>
#include <string.h>

#include "core/const.h"
#include "core/mem.h"
#include "core/newton2.h"

struct core_bearing_plain_ws {
    core_plain_geom g;
    core_bearing_opts opts;
    size_t n_films;
    core_film_ws **film;
    size_t *nt;     /* intervals of each film */
    double *theta0; /* start angle of each film */
    double arc;     /* arc of each film */
    double *h;      /* samples scratch (largest film) */
    double *gxy;    /* two columns of g samples, ld = ns_max */
    double *cs;     /* cos, sin of film f's sample angles at cs[2 (f ns_max + s)] (made once:
                       the trigonometry was 14 % of a speed sweep) */
    size_t ns_max;
    double ex, ey; /* last equilibrium, m (warm start) */
    int have_eq;
    core_film_track track;       /* equilibria of the ascending speeds before (predictor) */
    double p_scale;              /* Pa per unit P at the last solve */
    core_bearing_plain_ws *half; /* the same bearing with n_z / 2 (Richardson), or NULL */
};

static int finite_pos(double x)
{
    return isfinite(x) && x > 0;
}

core_bearing_plain_ws *core_bearing_plain_ws_create(const core_plain_geom *geom,
                                                    const core_bearing_opts *opts,
                                                    core_err *err)
{
    core_bearing_plain_ws *ws = NULL;
    if (!geom)
        goto bad;
    if (!finite_pos(geom->diameter) || !finite_pos(geom->length) || !finite_pos(geom->clearance) ||
        !finite_pos(geom->viscosity) || !(geom->clearance < 0.5 * geom->diameter)) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "plain bearing needs positive diameter, length, viscosity and a radial "
                     "clearance below the radius (D %g m, L %g m, c %g m, eta %g Pa s)",
                     geom ? geom->diameter : 0, geom ? geom->length : 0, geom ? geom->clearance : 0,
                     geom ? geom->viscosity : 0);
        return NULL;
    }
    if (geom->model != CORE_PLAIN_FINITE && geom->model != CORE_PLAIN_SHORT)
        goto bad;
    if (geom->n_grooves > 0 &&
        (!(geom->groove_arc >= 0) || !isfinite(geom->first_groove) ||
         !((double)geom->n_grooves * geom->groove_arc < 2 * CORE_PI - 1e-9) ||
         geom->n_grooves > 64)) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "%zu grooves of %g rad leave no land (need count * arc < 2 pi, count <= 64)",
                     geom->n_grooves, geom->groove_arc);
        return NULL;
    }
    ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto oom;
    ws->g = *geom;
    if (opts)
        ws->opts = *opts;
    core_bearing_opts_defaults(&ws->opts, 0);
    if (geom->model == CORE_PLAIN_SHORT)
        return ws;
    ws->n_films = geom->n_grooves > 0 ? geom->n_grooves : 1;
    ws->film = core_calloc(ws->n_films, sizeof *ws->film);
    ws->nt = core_calloc(ws->n_films, sizeof *ws->nt);
    ws->theta0 = core_calloc(ws->n_films, sizeof *ws->theta0);
    if (!ws->film || !ws->nt || !ws->theta0)
        goto oom;
    if (geom->n_grooves == 0) {
        ws->arc = 2 * CORE_PI;
        ws->nt[0] = ws->opts.n_theta;
        ws->theta0[0] = 0;
    } else {
        double pitch = 2 * CORE_PI / (double)geom->n_grooves;
        ws->arc = pitch - geom->groove_arc;
        size_t nt = (size_t)lround((double)ws->opts.n_theta * ws->arc / (2 * CORE_PI));
        if (nt < 12)
            nt = 12;
        for (size_t f = 0; f < ws->n_films; f++) {
            ws->nt[f] = nt;
            ws->theta0[f] = geom->first_groove + 0.5 * geom->groove_arc + (double)f * pitch;
        }
    }
    for (size_t f = 0; f < ws->n_films; f++) {
        ws->film[f] = core_film_ws_create(ws->nt[f], ws->opts.n_z, geom->n_grooves == 0,
                                          ws->opts.max_active, err);
        if (!ws->film[f]) {
            core_bearing_plain_ws_destroy(ws);
            return NULL;
        }
        if (ws->opts.node_boundary)
            core_film_set_subgrid(ws->film[f], 0);
        core_film_set_vertex(ws->film[f], !ws->opts.ratio_boundary);
        size_t ns = core_film_n_samples(ws->film[f]);
        if (ns > ws->ns_max)
            ws->ns_max = ns;
    }
    ws->h = core_malloc(ws->ns_max * sizeof *ws->h);
    ws->gxy = core_malloc(2 * ws->ns_max * sizeof *ws->gxy);
    ws->cs = core_malloc(2 * ws->n_films * ws->ns_max * sizeof *ws->cs);
    if (!ws->h || !ws->gxy || !ws->cs)
        goto oom;
    for (size_t f = 0; f < ws->n_films; f++)
        for (size_t s = 0; s < 2 * ws->nt[f] + 1; s++) {
            double th = ws->theta0[f] + (double)s * ws->arc / (double)(2 * ws->nt[f]);
            ws->cs[2 * (f * ws->ns_max + s)] = cos(th);
            ws->cs[2 * (f * ws->ns_max + s) + 1] = sin(th);
        }
    if (ws->opts.richardson > 0 && ws->opts.n_z >= 4 && ws->opts.n_z % 2 == 0) {
        /* the axial error falls like n_z^-2 (docs/bearing_mesh.md): a companion with half the
         * axial intervals gives the Richardson estimate at a quarter of the cost */
        core_bearing_opts ho = ws->opts;
        ho.n_z /= 2;
        ho.richardson = -1;
        ws->half = core_bearing_plain_ws_create(geom, &ho, err);
        if (!ws->half) {
            core_bearing_plain_ws_destroy(ws);
            return NULL;
        }
    }
    return ws;
bad:
    core_err_set(err, CORE_E_INVALID, __func__, "plain bearing geometry missing or bad model");
    return NULL;
oom:
    core_bearing_plain_ws_destroy(ws);
    core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for a plain bearing workspace");
    return NULL;
}

void core_bearing_plain_ws_destroy(core_bearing_plain_ws *ws)
{
    if (!ws)
        return;
    core_bearing_plain_ws_destroy(ws->half);
    if (ws->film)
        for (size_t f = 0; f < ws->n_films; f++)
            core_film_ws_destroy(ws->film[f]);
    core_free(ws->cs);
    core_free(ws->gxy);
    core_free(ws->h);
    core_free(ws->theta0);
    core_free(ws->nt);
    core_free(ws->film);
    core_free(ws);
}

size_t core_bearing_plain_n_films(const core_bearing_plain_ws *ws)
{
    return ws->n_films;
}

/* Angle from the load line w to the displacement e, positive in the spin sense (x -> y). */
static double attitude_of(const double w[2], double ex, double ey)
{
    if (ex == 0 && ey == 0)
        return 0;
    return atan2(w[0] * ey - w[1] * ex, w[0] * ex + w[1] * ey);
}

/* ---- short bearing (Ocvirk), docs/benchmarks.md §4.1 ------------------------------------- */

static double ocvirk_sommerfeld(double e)
{
    double pi2 = CORE_PI * CORE_PI, q = 1 - e * e;
    return q * q / (e * sqrt(pi2 * q + 16 * e * e));
}

static core_code solve_short(core_bearing_plain_ws *ws,
                             double omega,
                             const double load[2],
                             core_bearing_result *out,
                             core_err *err)
{
    const core_plain_geom *g = &ws->g;
    double f0 = hypot(load[0], load[1]);
    if (!(f0 > 0) || !isfinite(f0))
        return core_err_set(err, CORE_E_INVALID, "core_bearing_plain_solve",
                            "the short-bearing closed form needs a nonzero finite load");
    double D = g->diameter, L = g->length, c = g->clearance, eta = g->viscosity;
    double ss = D * omega * eta * L * L * L / (8 * c * c * f0);
    /* S_s(eps) falls monotonically from +inf to 0 on (0, 1): bisection to round-off */
    double lo = 0, hi = 1;
    for (int it = 0; it < 200 && hi - lo > 1e-16; it++) {
        double mid = 0.5 * (lo + hi);
        if (ocvirk_sommerfeld(mid) > ss)
            lo = mid;
        else
            hi = mid;
    }
    double e = 0.5 * (lo + hi), e2 = e * e, q = 1 - e2, sq = sqrt(q);
    double pi = CORE_PI, pi2 = pi * pi;
    double phi = atan2(pi * sq, 4 * e);
    double h0 = pow(pi2 * q + 16 * e2, -1.5);
    double a[2][2], b[2][2];
    a[0][0] = 4 * h0 * (pi2 * (2 - e2) + 16 * e2);
    a[0][1] = h0 * pi * (pi2 * q * q - 16 * e2 * e2) / (e * sq);
    a[1][0] = -h0 * pi * (pi2 * q * (1 + 2 * e2) + 32 * e2 * (1 + e2)) / (e * sq);
    a[1][1] = 4 * h0 * (pi2 * (1 + 2 * e2) + 32 * e2 * (1 + e2) / q);
    b[0][0] = 2 * pi * h0 * sq * (pi2 * (1 + 2 * e2) - 16 * e2) / e;
    b[0][1] = b[1][0] = -8 * h0 * (pi2 * (1 + 2 * e2) - 16 * e2);
    b[1][1] = 2 * pi * h0 * (pi2 * q * q + 48 * e2) / (e * sq);
    /* Friswell's frame: y_F against the load, x_F = y_F turned by -90 deg (spin x_F -> y_F) */
    double w[2] = {load[0] / f0, load[1] / f0};
    double rf[2][2] = {{-w[1], -w[0]}, {w[0], -w[1]}}; /* columns x_F, y_F */
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double sk = 0, sc = 0;
            for (int p = 0; p < 2; p++)
                for (int r = 0; r < 2; r++) {
                    sk += rf[i][p] * a[p][r] * rf[j][r];
                    sc += rf[i][p] * b[p][r] * rf[j][r];
                }
            out->coef.k[i][j] = f0 / c * sk;
            out->coef.c[i][j] = f0 / (c * omega) * sc;
        }
    /* journal centre: the load line turned by phi in the spin sense */
    out->ex = e * c * (w[0] * cos(phi) - w[1] * sin(phi));
    out->ey = e * c * (w[1] * cos(phi) + w[0] * sin(phi));
    out->omega = omega;
    out->coef.omega = omega;
    out->load[0] = load[0];
    out->load[1] = load[1];
    out->eccentricity_ratio = e;
    out->attitude = phi;
    out->min_film = c * (1 - e);
    /* p = 3 eta omega / c^2 (L^2/4 - z^2) e sin t / (1 + e cos t)^3, peak at z = 0 */
    double ct = (1 - sqrt(1 + 24 * e2)) / (4 * e), st = sqrt(1 - ct * ct);
    out->max_pressure = 3 * eta * omega / (c * c) * 0.25 * L * L * e * st / pow(1 + e * ct, 3);
    double R = 0.5 * D;
    out->power_loss = 2 * pi * eta * R * R * R * omega * omega * L / (c * sq);
    out->iterations = 0;
    return CORE_OK;
}

/* ---- finite bearing ------------------------------------------------------------------ */

/* Thickness and g samples of film f at journal position (X, Y) into ws->h and ws->gxy;
 * returns min H. */
static double film_samples(core_bearing_plain_ws *ws, size_t f, double X, double Y)
{
    size_t nt = ws->nt[f], ns = 2 * nt + 1, ld = ws->ns_max;
    double hmin = INFINITY;
    const double *cs = ws->cs + 2 * f * ld;
    for (size_t s = 0; s < ns; s++) {
        double ct = cs[2 * s], st = cs[2 * s + 1];
        ws->h[s] = 1 - X * ct - Y * st;
        ws->gxy[s] = -ct;
        ws->gxy[s + ld] = -st;
        if (ws->h[s] < hmin)
            hmin = ws->h[s];
    }
    return hmin;
}

/* Stiffness K and damping C (x, y) of every film at the state its last films_eval left (the
 * converged one), from the linearized problems with the sub-grid boundary (one factor per
 * film): the Newton iterations use the static problem's own Jacobian instead (films_eval),
 * so these solves are made once per speed. */
static core_code
films_linear(core_bearing_plain_ws *ws, double X, double Y, double K[4], double C[4], core_err *err)
{
    for (int q = 0; q < 4; q++)
        K[q] = C[q] = 0;
    for (size_t f = 0; f < ws->n_films; f++) {
        double kf[4], cf[4];
        film_samples(ws, f, X, Y);
        for (size_t r = 0; r < 2; r++) {
            core_code rc =
                core_film_stiffness_column(ws->film[f], 2, ws->gxy, ws->ns_max, r, kf + 2 * r, err);
            if (rc == CORE_OK)
                rc = core_film_damping_column(ws->film[f], 2, ws->gxy, ws->ns_max, r, cf + 2 * r,
                                              err);
            if (rc != CORE_OK)
                return rc;
        }
        for (int i = 0; i < 4; i++) {
            K[i] += kf[i];
            C[i] += cf[i];
        }
    }
    return CORE_OK;
}

/* The static problem's stiffness K (x, y) of every film at the state its last films_eval left:
 * the consistent Newton Jacobian, one solve per column with each film's own factor
 * (core_film_static_stiffness_column). Made only where a Newton step follows. */
static core_code
films_static_k(core_bearing_plain_ws *ws, double X, double Y, double K[4], core_err *err)
{
    for (int q = 0; q < 4; q++)
        K[q] = 0;
    for (size_t f = 0; f < ws->n_films; f++) {
        double kf[4];
        film_samples(ws, f, X, Y);
        for (size_t r = 0; r < 2; r++) {
            core_code rc = core_film_static_stiffness_column(ws->film[f], 2, ws->gxy, ws->ns_max, r,
                                                             kf + 2 * r, err);
            if (rc != CORE_OK)
                return rc;
        }
        for (int i = 0; i < 4; i++)
            K[i] += kf[i];
    }
    return CORE_OK;
}

/* Solve every film at journal position (X, Y) = e / c; sums the dimensionless force F;
 * hmin = min H. */
static core_code
films_eval(core_bearing_plain_ws *ws, double X, double Y, double F[2], double *hmin, core_err *err)
{
    double half = ws->g.length / ws->g.diameter; /* L / (2 R) */
    F[0] = F[1] = 0;
    *hmin = INFINITY;
    for (size_t f = 0; f < ws->n_films; f++) {
        size_t ld = ws->ns_max;
        double hf = film_samples(ws, f, X, Y);
        if (hf < *hmin)
            *hmin = hf;
        if (!(*hmin > 0))
            return CORE_E_INVALID; /* caller backs off; no error recorded */
        core_code rc = core_film_solve(ws->film[f], ws->h, ws->arc, half, err);
        if (rc != CORE_OK)
            return rc;
        double q[2];
        core_film_forces(ws->film[f], 2, ws->gxy, ld, q);
        F[0] += q[0];
        F[1] += q[1];
    }
    return CORE_OK;
}

/* Smallest h/c over the lands: 1 - |e| where the line of centres crosses a land, else at
 * the nearest land edge (the sampled minimum would miss it by the sample spacing). */
static double exact_min_film(const core_bearing_plain_ws *ws, double X, double Y)
{
    double e = hypot(X, Y), te = atan2(Y, X), best = INFINITY;
    for (size_t f = 0; f < ws->n_films; f++) {
        double rel = fmod(te - ws->theta0[f], 2 * CORE_PI);
        if (rel < 0)
            rel += 2 * CORE_PI;
        if (ws->g.n_grooves == 0 || rel <= ws->arc)
            return 1 - e;
        for (int edge = 0; edge < 2; edge++) {
            double th = ws->theta0[f] + (edge ? ws->arc : 0.0);
            double h = 1 - X * cos(th) - Y * sin(th);
            best = h < best ? h : best;
        }
    }
    return best;
}

/* The film equilibrium as a core_newton2 problem (dimensionless forces, units of ps R^2). */
typedef struct plain_newton {
    core_bearing_plain_ws *ws;
    double wn, scale; /* load norm; the force convergence is judged against */
    double hmin;
} plain_newton;

static int plain_converged(void *ctx, const double e[2], double rn)
{
    const plain_newton *p = ctx;
    return rn <= p->ws->opts.tol * p->scale || (p->wn == 0 && e[0] == 0 && e[1] == 0);
}

static core_code plain_stiffness(void *ctx, const double e[2], double K[4], core_err *err)
{
    plain_newton *p = ctx;
    return films_static_k(p->ws, e[0], e[1], K, err);
}

/* Outside the admissible eccentricity: CORE_E_INVALID with err clear (a skipped trial). */
static core_code plain_force(void *ctx, const double e[2], double F[2], core_err *err)
{
    plain_newton *p = ctx;
    if (hypot(e[0], e[1]) > 1 - p->ws->opts.min_film)
        return CORE_E_INVALID;
    return films_eval(p->ws, e[0], e[1], F, &p->hmin, err);
}

static void plain_accept(void *ctx)
{
    (void)ctx; /* the films hold the accepted (last evaluated) state */
}

static const core_newton2_ops plain_newton_ops = {plain_converged, plain_stiffness, plain_force,
                                                  plain_accept};

static core_code solve_finite(core_bearing_plain_ws *ws,
                              double omega,
                              const double load[2],
                              core_bearing_result *out,
                              core_err *err)
{
    const core_plain_geom *g = &ws->g;
    double R = 0.5 * g->diameter, c = g->clearance, eta = g->viscosity;
    double ps = 6 * eta * omega * R * R / (c * c); /* Pa per unit P */
    double fs = ps * R * R;                        /* N per unit dimensionless force */
    double W[2] = {load[0] / fs, load[1] / fs}, wn = hypot(W[0], W[1]);
    double X, Y;
    if (ws->have_eq) {
        X = ws->ex / c;
        Y = ws->ey / c;
        /* ascending speeds: extrapolate the last equilibria in log omega (a much closer
         * Newton start, one evaluation less per speed; the same converged state) */
        core_film_track_predict(&ws->track, omega, 1 - ws->opts.min_film, &X, &Y);
    } else if (wn > 0) {
        /* start on the Ocvirk solution's side of the load line, moderate eccentricity */
        X = 0.3 * (W[0] * cos(1.0) - W[1] * sin(1.0)) / wn;
        Y = 0.3 * (W[1] * cos(1.0) + W[0] * sin(1.0)) / wn;
    } else {
        X = Y = 0;
    }
    double F[2], K[4], C[4], hmin;
    core_code rc = films_eval(ws, X, Y, F, &hmin, err);
    if (rc == CORE_E_INVALID && err && err->code == CORE_OK) {
        X = Y = 0; /* warm start infeasible: restart centred */
        rc = films_eval(ws, X, Y, F, &hmin, err);
    }
    if (rc != CORE_OK)
        return rc;
    double scale = wn > 0 ? wn : hypot(F[0], F[1]) + 1e-300;
    plain_newton pn = {ws, wn, scale, 0};
    double e[2] = {X, Y};
    size_t it = 0;
    core_newton2_status st;
    rc = core_newton2_solve(&plain_newton_ops, &pn, W, ws->opts.max_iter, e, F, &it, &st, err);
    if (rc != CORE_OK)
        return rc;
    X = e[0];
    Y = e[1];
    if (st == CORE_NEWTON2_MAX_ITER)
        return core_err_set(err, CORE_E_NOCONV, "core_bearing_plain_solve",
                            "no film equilibrium within %zu Newton steps (residual %.3g of "
                            "the load, eccentricity %.4f)",
                            ws->opts.max_iter, hypot(F[0] + W[0], F[1] + W[1]) / scale,
                            hypot(X, Y));
    if (st == CORE_NEWTON2_STALLED)
        return core_err_set(err, CORE_E_NOCONV, "core_bearing_plain_solve",
                            "Newton step left the clearance circle (eccentricity %.4f)",
                            hypot(X, Y));
    rc = films_linear(ws, X, Y, K, C, err);
    if (rc != CORE_OK)
        return rc;
    memset(out, 0, sizeof *out);
    out->omega = omega;
    out->load[0] = load[0];
    out->load[1] = load[1];
    out->ex = X * c;
    out->ey = Y * c;
    out->eccentricity_ratio = hypot(X, Y);
    double w[2] = {wn > 0 ? W[0] / wn : 1, wn > 0 ? W[1] / wn : 0};
    out->attitude = attitude_of(w, X, Y);
    out->min_film = exact_min_film(ws, X, Y) * c;
    double pmax = 0, petroff = 0;
    for (size_t f = 0; f < ws->n_films; f++) {
        double pm = core_film_max_pressure(ws->film[f]);
        if (pm > pmax)
            pmax = pm;
        petroff += core_film_petroff(ws->film[f]);
    }
    out->max_pressure = pmax * ps;
    out->power_loss = eta * omega * omega * R * R * R * R / c * petroff;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            out->coef.k[i][j] = fs / c * K[i + 2 * j];
            out->coef.c[i][j] = fs / (c * omega) * C[i + 2 * j];
        }
    out->coef.omega = omega;
    out->iterations = it;
    if (!ws->have_eq)
        ws->track.n = 0;
    core_film_track_push(&ws->track, omega, X, Y);
    ws->ex = out->ex;
    ws->ey = out->ey;
    ws->have_eq = 1;
    ws->p_scale = ps;
    return CORE_OK;
}

/* Richardson extrapolation over the axial mesh: v = v_f + (v_f - v_c) / 3 for the journal
 * position and the eight coefficients (error ~ n_z^-2, docs/bearing_mesh.md); eccentricity,
 * attitude and minimum film follow from the extrapolated position; pressure, loss and the
 * warm start stay those of the fine mesh. */
static void
richardson(const core_bearing_plain_ws *ws, core_bearing_result *f, const core_bearing_result *c)
{
    double cl = ws->g.clearance;
    f->ex += (f->ex - c->ex) / 3;
    f->ey += (f->ey - c->ey) / 3;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            f->coef.k[i][j] += (f->coef.k[i][j] - c->coef.k[i][j]) / 3;
            f->coef.c[i][j] += (f->coef.c[i][j] - c->coef.c[i][j]) / 3;
        }
    double X = f->ex / cl, Y = f->ey / cl, wn = hypot(f->load[0], f->load[1]);
    double w[2] = {wn > 0 ? f->load[0] / wn : 1, wn > 0 ? f->load[1] / wn : 0};
    f->eccentricity_ratio = hypot(X, Y);
    f->attitude = attitude_of(w, X, Y);
    f->min_film = exact_min_film(ws, X, Y) * cl;
}

core_code core_bearing_plain_solve(core_bearing_plain_ws *ws,
                                   double omega,
                                   const double load[2],
                                   core_bearing_result *out,
                                   core_err *err)
{
    if (!(omega > 0) || !isfinite(omega))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "spin speed must be positive (got %g rad/s): a fluid film has no "
                            "stiffness at standstill",
                            omega);
    if (!isfinite(load[0]) || !isfinite(load[1]))
        return core_err_set(err, CORE_E_INVALID, __func__, "bearing load must be finite");
    if (ws->g.model == CORE_PLAIN_SHORT)
        return solve_short(ws, omega, load, out, err);
    core_err local;
    core_err_clear(&local);
    core_code rc = solve_finite(ws, omega, load, out, &local);
    if (rc == CORE_OK && ws->half) {
        core_bearing_result coarse;
        rc = solve_finite(ws->half, omega, load, &coarse, &local);
        if (rc == CORE_OK)
            richardson(ws, out, &coarse);
        else
            ws->half->have_eq = 0;
    }
    if (rc != CORE_OK) {
        ws->have_eq = 0;
        if (local.code == CORE_OK)
            core_err_set(&local, rc, __func__, "film evaluation failed");
        core_err_set(err, local.code, local.where, "%s", local.detail);
    }
    return rc;
}

core_code core_bearing_plain_pressure(const core_bearing_plain_ws *ws,
                                      size_t f,
                                      double *out,
                                      size_t ld,
                                      size_t *n_theta_nodes,
                                      size_t *n_z_nodes,
                                      double *theta0,
                                      double *arc,
                                      core_err *err)
{
    if (ws->g.model == CORE_PLAIN_SHORT || f >= ws->n_films || !ws->have_eq)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "no pressure field: film %zu of %zu, short model %d, solved %d", f,
                            ws->n_films, ws->g.model == CORE_PLAIN_SHORT, ws->have_eq);
    if (theta0)
        *theta0 = ws->theta0[f];
    if (arc)
        *arc = ws->arc;
    return core_film_pressure_field(ws->film[f], ws->p_scale, out, ld, n_theta_nodes, n_z_nodes,
                                    err);
}
