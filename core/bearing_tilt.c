/* core/bearing_tilt.c — tilting-pad journal bearing (see bearing_tilt.h). */
#include "core/bearing_tilt.h"

#include <math.h>
#include <string.h>

#include "core/const.h"
#include "core/mem.h"
#include "core/newton2.h"

/* Pad moments are converged to this fraction of opts.tol: with the tilt predictor a pad often
 * lands just inside the tolerance in one solve, and the coefficients (which feel the tilt
 * error about 100 times amplified) then stay within ~1e-9 of a fully converged state. */
#define TILT_MOMENT_TOL 1e-2

/* Dimensionless coordinates: X = ex / C_p, Y = ey / C_p, D = R delta / C_p. */
typedef struct pad_state {
    double d;    /* tilt D */
    double q[3]; /* generalized forces (x, y, tilt) */
    double k[9]; /* column-major 3 x 3 */
    double c[9];
    double hmin;
    double x, y; /* journal position of this state (tilt predictor) */
} pad_state;

struct core_bearing_tilt_ws {
    core_tilt_geom g;
    core_bearing_opts opts;
    core_film_ws **film;
    pad_state *pad;
    double *h;    /* samples scratch */
    double *gq;   /* 3 columns of samples, ld = ns */
    double *trig; /* per pad 4 ns: cos th, sin th, cos(th - th_p), sin(th - th_p) */
    double *g2;   /* pad-relative basis -cos(phi), -sin(phi), ld = ns (the same for every pad) */
    size_t ns;
    double X, Y; /* last equilibrium */
    int have_eq;
    core_film_track track; /* equilibria of the ascending speeds before (predictor) */
    double omega;          /* spin of the last equilibrium */
    double p_scale;        /* Pa per unit P */
};

static int finite_pos(double x)
{
    return isfinite(x) && x > 0;
}

core_bearing_tilt_ws *core_bearing_tilt_ws_create(const core_tilt_geom *geom,
                                                  const core_bearing_opts *opts,
                                                  core_err *err)
{
    core_bearing_tilt_ws *ws = NULL;
    if (!geom || !finite_pos(geom->diameter) || !finite_pos(geom->length) ||
        !finite_pos(geom->clearance) || !finite_pos(geom->viscosity) ||
        !(geom->clearance < 0.5 * geom->diameter) || geom->pads < 1 ||
        geom->pads > CORE_TILT_MAX_PADS || !finite_pos(geom->pad_arc) ||
        !((double)geom->pads * geom->pad_arc < 2 * CORE_PI) || !(geom->pivot_offset > 0) ||
        !(geom->pivot_offset < 1) || !(geom->preload >= 0) || !(geom->preload < 1) ||
        !isfinite(geom->first_pivot) || !(geom->pad_inertia >= 0) || !isfinite(geom->pad_inertia)) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "tilting-pad bearing needs positive D, L, C_p < D/2 and viscosity, 1..%d "
                     "pads whose arcs fit in 360 deg, pivot offset and preload in [0, 1), "
                     "pad inertia >= 0",
                     CORE_TILT_MAX_PADS);
        return NULL;
    }
    ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto oom;
    ws->g = *geom;
    if (opts)
        ws->opts = *opts;
    core_bearing_opts_defaults(&ws->opts, 1);
    ws->film = core_calloc(geom->pads, sizeof *ws->film);
    ws->pad = core_calloc(geom->pads, sizeof *ws->pad);
    if (!ws->film || !ws->pad)
        goto oom;
    for (size_t p = 0; p < geom->pads; p++) {
        ws->film[p] =
            core_film_ws_create(ws->opts.n_theta, ws->opts.n_z, 0, ws->opts.max_active, err);
        if (!ws->film[p]) {
            core_bearing_tilt_ws_destroy(ws);
            return NULL;
        }
    }
    ws->ns = core_film_n_samples(ws->film[0]);
    ws->h = core_malloc(ws->ns * sizeof *ws->h);
    ws->gq = core_malloc(3 * ws->ns * sizeof *ws->gq);
    ws->g2 = core_malloc(2 * ws->ns * sizeof *ws->g2);
    ws->trig = core_malloc(4 * ws->ns * geom->pads * sizeof *ws->trig);
    if (!ws->h || !ws->gq || !ws->g2 || !ws->trig)
        goto oom;
    for (size_t p = 0, nt = (ws->ns - 1) / 2; p < geom->pads; p++) {
        /* the sample angles never change: their sines and cosines are made once */
        double thp = geom->first_pivot + (double)p * 2 * CORE_PI / (double)geom->pads;
        double th0 = thp - geom->pivot_offset * geom->pad_arc, *t = ws->trig + 4 * ws->ns * p;
        for (size_t s = 0; s < ws->ns; s++) {
            double th = th0 + (double)s * geom->pad_arc / (double)(2 * nt);
            t[4 * s] = cos(th);
            t[4 * s + 1] = sin(th);
            t[4 * s + 2] = cos(th - thp);
            t[4 * s + 3] = sin(th - thp);
        }
    }
    for (size_t s = 0, nt = (ws->ns - 1) / 2; s < ws->ns; s++) {
        double phi = (-geom->pivot_offset + (double)s / (double)(2 * nt)) * geom->pad_arc;
        ws->g2[s] = -cos(phi);
        ws->g2[s + ws->ns] = -sin(phi);
    }
    return ws;
oom:
    core_bearing_tilt_ws_destroy(ws);
    core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for a tilting-pad workspace");
    return NULL;
}

void core_bearing_tilt_ws_destroy(core_bearing_tilt_ws *ws)
{
    if (!ws)
        return;
    if (ws->film)
        for (size_t p = 0; p < ws->g.pads; p++)
            core_film_ws_destroy(ws->film[p]);
    core_free(ws->trig);
    core_free(ws->g2);
    core_free(ws->gq);
    core_free(ws->h);
    core_free(ws->pad);
    core_free(ws->film);
    core_free(ws);
}

static double pivot_angle(const core_bearing_tilt_ws *ws, size_t p)
{
    return ws->g.first_pivot + (double)p * 2 * CORE_PI / (double)ws->g.pads;
}

/* a3 = T^T a2 T (3 x 3 over x, y, tilt from 2 x 2 over the pad-relative basis, column-major):
 * g_x = cos(tp) g_r - sin(tp) g_t, g_y = sin(tp) g_r + cos(tp) g_t, g_tilt = g_t with
 * g_r = -cos(phi), g_t = -sin(phi), so column q of T holds g_q's basis coefficients. */
static void basis_to_xyd(double tp, const double a2[4], double a3[9])
{
    double t[2][3] = {{cos(tp), sin(tp), 0}, {-sin(tp), cos(tp), 1}};
    for (int q = 0; q < 3; q++)
        for (int r = 0; r < 3; r++) {
            double v = 0;
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    v += t[a][q] * a2[a + 2 * b] * t[b][r];
            a3[q + 3 * r] = v;
        }
}

/* Stiffness of pad p from the film's current solution (its last pad_eval). The film thickness
 * of a pad depends on x, y and tilt only through two pad-relative shapes (-cos, -sin of the
 * angle from the pivot), so two linearized solves give all 3 x 3 (by linearity, equal to the
 * direct x, y, tilt solves to rounding); the damping waits for the equilibrium (pad_damping). */
static core_code pad_finish(core_bearing_tilt_ws *ws, size_t p, pad_state *st, core_err *err)
{
    double k2[4];
    for (size_t r = 0; r < 2; r++) {
        core_code rc =
            core_film_stiffness_column(ws->film[p], 2, ws->g2, ws->ns, r, k2 + 2 * r, err);
        if (rc != CORE_OK)
            return rc;
    }
    basis_to_xyd(pivot_angle(ws, p), k2, st->k);
    return CORE_OK;
}

/* Damping of pad p at its last pad_eval (the converged state), sharing the stiffness's
 * factor. */
static core_code pad_damping(core_bearing_tilt_ws *ws, size_t p, core_err *err)
{
    double c2[4];
    for (size_t r = 0; r < 2; r++) {
        core_code rc = core_film_damping_column(ws->film[p], 2, ws->g2, ws->ns, r, c2 + 2 * r, err);
        if (rc != CORE_OK)
            return rc;
    }
    basis_to_xyd(pivot_angle(ws, p), c2, ws->pad[p].c);
    return CORE_OK;
}

/* Solve pad p's film at (X, Y, D). Returns CORE_E_INVALID without recording an error when the
 * film would close (h/C_p below min_film), so callers can back off. */
static core_code pad_eval(core_bearing_tilt_ws *ws,
                          size_t p,
                          double X,
                          double Y,
                          double D,
                          int full,
                          pad_state *st,
                          core_err *err)
{
    const core_tilt_geom *g = &ws->g;
    const double *t = ws->trig + 4 * ws->ns * p;
    size_t ns = ws->ns;
    st->hmin = INFINITY;
    for (size_t s = 0; s < ns; s++) {
        double ct = t[4 * s], sn = t[4 * s + 1], cr = t[4 * s + 2], sr = t[4 * s + 3];
        ws->h[s] = 1 - g->preload * cr - X * ct - Y * sn - D * sr;
        ws->gq[s] = -ct;
        ws->gq[s + ns] = -sn;
        ws->gq[s + 2 * ns] = -sr;
        if (ws->h[s] < st->hmin)
            st->hmin = ws->h[s];
    }
    if (!(st->hmin >= ws->opts.min_film))
        return CORE_E_INVALID;
    core_code rc = core_film_solve(ws->film[p], ws->h, g->pad_arc, g->length / g->diameter, err);
    if (rc != CORE_OK)
        return rc;
    st->d = D;
    st->x = X;
    st->y = Y;
    core_film_forces(ws->film[p], 3, ws->gq, ns, st->q);
    if (full)
        return pad_finish(ws, p, st, err);
    return CORE_OK; /* tilt iterations use secant slopes: forces only */
}

/* -dQ_tilt/dD of pad p's film at its last pad_eval: the static problem's own derivative
 * (core_film_static_stiffness_column, one solve with that solve's factor, cheaper than a
 * film solve), so the tilt iteration is Newton's. NAN for a dry film or on failure. */
static double pad_kdd(core_bearing_tilt_ws *ws, size_t p)
{
    double k2[2];
    if (core_film_static_stiffness_column(ws->film[p], 2, ws->g2, ws->ns, 1, k2, NULL) != CORE_OK)
        return NAN;
    return k2[1] > 0 ? k2[1] : NAN;
}

/* Tilt range (dmin, dmax) that keeps h/C_p >= min_film on pad p at journal (X, Y): beyond
 * dmax the trailing edge closes, below dmin the leading edge. */
static void pad_tilt_range(
    const core_bearing_tilt_ws *ws, size_t p, double X, double Y, double *dmin, double *dmax)
{
    const core_tilt_geom *g = &ws->g;
    const double *t = ws->trig + 4 * ws->ns * p;
    *dmin = -INFINITY;
    *dmax = INFINITY;
    for (size_t s = 0; s < ws->ns; s++) {
        double sr = t[4 * s + 3];
        if (sr == 0)
            continue;
        double h0 = 1 - g->preload * t[4 * s + 2] - X * t[4 * s] - Y * t[4 * s + 1];
        double d = (h0 - ws->opts.min_film) / sr;
        if (sr > 0 && d < *dmax)
            *dmax = d;
        if (sr < 0 && d > *dmin)
            *dmin = d;
    }
}

#define TILT_PROBES 16 /* samples of Q between the dry tilt and closure */

/* Sample pad p's moment at TILT_PROBES tilts from d_dry (a pressure-free film) towards the
 * trailing-edge closure d_max. If a pressurised sample has Q > 0 and a later one Q < 0, *pos
 * gets the last Q > 0 state and *neg the first Q < 0 state after it (neg->d > pos->d);
 * otherwise neg->d = pos->d = d_dry. Uniform samples in the tilt relative to the journal make
 * the outcome a function of the pad's radial clearance only (mirror pads agree). */
static core_code probe_loaded(core_bearing_tilt_ws *ws,
                              size_t p,
                              double X,
                              double Y,
                              double d_dry,
                              double d_max,
                              pad_state *pos,
                              pad_state *neg,
                              core_err *err)
{
    pad_state st;
    int have_pos = 0;
    pos->d = neg->d = d_dry;
    for (int k = 1; k < TILT_PROBES; k++) {
        double d = d_dry + (d_max - d_dry) * (double)k / TILT_PROBES;
        core_code rc = pad_eval(ws, p, X, Y, d, 0, &st, err);
        if (rc == CORE_E_INVALID && err->code == CORE_OK)
            break; /* film closes: no further samples */
        if (rc != CORE_OK)
            return rc;
        int dry = fabs(st.q[0]) + fabs(st.q[1]) == 0;
        if (!dry && st.q[2] > 0) {
            *pos = st;
            have_pos = 1;
        } else if (have_pos && !dry && st.q[2] < 0) {
            *neg = st;
            return CORE_OK;
        }
    }
    neg->d = pos->d = d_dry;
    return CORE_OK;
}

/* Moment equilibrium of pad p at journal (X, Y): the stable root of Q_tilt(D) = 0, where Q
 * falls from + to - as D grows. Near D = 0 a lightly loaded preloaded pad can have
 * dQ/dD > 0, and a pad tilted far back has a diverging, pressure-free film (Q = 0 but no
 * load), so plain Newton can run to the wrong root. Instead: search from the warm start
 * towards the sign change (upwards while Q > 0 or the film carries no pressure, downwards
 * while Q < 0, never past the tilt that closes the trailing edge), then secant steps
 * (first slope: the pad's last converged k_dd) safeguarded by bisection inside the bracket;
 * only the converged state gets the linearized solves. If Q < 0 turns into a pressure-free film
 * before turning positive, the pad carries no load in equilibrium (e.g. a central pivot, no
 * preload, on the unloaded side) and that state is kept. */
static core_code
pad_equilibrium(core_bearing_tilt_ws *ws, size_t p, double X, double Y, core_err *err)
{
    pad_state cur, trial;
    memset(&cur, 0, sizeof cur);
    memset(&trial, 0, sizeof trial);
    double dmin, dmax;
    pad_tilt_range(ws, p, X, Y, &dmin, &dmax);
    double D = ws->g.lock_pads ? 0.0 : ws->pad[p].d;
    const pad_state *old = &ws->pad[p];
    if (!ws->g.lock_pads && old->k[8] > 0) {
        /* first-order predictor from the pad's last converged state (the moment stays zero
         * when k_dx dX + k_dy dY + k_dd dD = 0): late journal iterations then need about one
         * film solve per pad instead of three */
        double dD = -(old->k[2] * (X - old->x) + old->k[5] * (Y - old->y)) / old->k[8];
        if (isfinite(dD))
            D += dD;
    }
    if (!ws->g.lock_pads && !(D < dmax && D > dmin))
        D = (isfinite(dmin) && isfinite(dmax))
                ? 0.5 * (dmin + dmax)
                : (D >= dmax ? dmax - 0.1 * fabs(dmax) - 0.01 : dmin + 0.1 * fabs(dmin) + 0.01);
    core_code rc = pad_eval(ws, p, X, Y, D, ws->g.lock_pads, &cur, err);
    if (rc != CORE_OK || ws->g.lock_pads) {
        if (rc == CORE_OK)
            ws->pad[p] = cur;
        return rc;
    }
    double lo = -INFINITY, hi = dmax, step = 0.02;
    int lo_dry = 0, probed = 0;
    /* slope -dQ/dD: the film's own at each iterate, else the last converged state's or the
     * secant of the iterates */
    double kdd = ws->pad[p].k[8];
    for (size_t it = 0;; it++) {
        double m = cur.q[2], scale = fabs(cur.q[0]) + fabs(cur.q[1]);
        int dry = scale == 0;
        if (!dry && fabs(m) <= TILT_MOMENT_TOL * ws->opts.tol * scale)
            break;
        /* a pressure-free film sits on the low-tilt side of the root */
        if (m > 0 || dry) {
            lo = cur.d;
            lo_dry = dry;
        } else {
            hi = cur.d;
        }
        int bracket = isfinite(lo) && hi < dmax;
        if (bracket && hi - lo <= 1e-13 * (1 + fabs(hi))) {
            if (!lo_dry)
                break;
            /* A dry film next to Q < 0 is only one of the pad's states: further forward a
             * loaded, stable root (Q from + to -) can exist too. Which one the search meets
             * depends on the warm start, so a symmetric bearing could end lopsided (mirror
             * pads in different states). Rule, independent of history: the loaded root wins
             * when there is one; look for Q > 0 between the dry tilt and closure once. */
            if (!probed) {
                probed = 1;
                rc = probe_loaded(ws, p, X, Y, lo, dmax, &cur, &trial, err);
                if (rc != CORE_OK)
                    return rc;
                if (trial.d > cur.d) { /* bracket [cur.d (Q > 0), trial.d (Q < 0)] */
                    lo = cur.d;
                    lo_dry = 0;
                    hi = trial.d;
                    kdd = -(trial.q[2] - cur.q[2]) / (trial.d - cur.d);
                    if (!(kdd > 0))
                        kdd = NAN;
                    /* the film must hold cur's solution when the loop stops on it */
                    rc = pad_eval(ws, p, X, Y, lo, 0, &cur, err);
                    if (rc != CORE_OK)
                        return rc;
                    continue;
                }
            }
            /* no loaded root between a dry film and Q < 0: the pad carries nothing */
            rc = pad_eval(ws, p, X, Y, lo, 0, &cur, err);
            if (rc != CORE_OK)
                return rc;
            break;
        }
        if (it >= ws->opts.max_iter)
            return core_err_set(err, CORE_E_NOCONV, "core_bearing_tilt_solve",
                                "pad %zu found no moment equilibrium within %zu steps (moment "
                                "%.3g of its force)",
                                p + 1, ws->opts.max_iter, dry ? 0.0 : fabs(m) / scale);
        double next;
        /* Newton with the film's own slope where it is stable (> 0) and the step stays in
         * the bracket (or, without one, is shorter than the search step: the root is near),
         * else the secant step, else bisection / the search */
        double kex = dry ? NAN : pad_kdd(ws, p);
        double nex = kex > 0 ? cur.d + m / kex : NAN;
        double newton = (kdd > 0 && !dry) ? cur.d + m / kdd : NAN;
        if (bracket && isfinite(nex) && nex > lo && nex < hi) {
            next = nex;
        } else if (bracket) {
            next = (isfinite(newton) && newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
        } else if (isfinite(nex) && fabs(nex - cur.d) < step && nex > dmin && nex < dmax) {
            next = nex;
        } else if (!isfinite(lo)) {
            next = cur.d - step; /* Q < 0: tilt back until Q > 0, short of closing */
            if (next < 0.5 * (cur.d + dmin))
                next = 0.5 * (cur.d + dmin);
            step *= 2;
        } else {
            next = cur.d + step; /* Q > 0 or dry: tilt forward, short of closing */
            if (next > 0.5 * (cur.d + dmax))
                next = 0.5 * (cur.d + dmax);
            step *= 2;
        }
        rc = pad_eval(ws, p, X, Y, next, 0, &trial, err);
        if (rc != CORE_OK)
            return rc;
        double sec = -(trial.q[2] - cur.q[2]) / (trial.d - cur.d);
        kdd = (isfinite(sec) && sec > 0) ? sec : NAN;
        cur = trial;
    }
    /* the film still holds the solution at cur.d: coefficients without a new solve; the
     * g samples were overwritten only by this pad's evaluations */
    rc = pad_finish(ws, p, &cur, err);
    ws->pad[p] = cur;
    return rc;
}

/* All pads in equilibrium at (X, Y): total force F and statically condensed stiffness K. */
static core_code journal_eval(core_bearing_tilt_ws *ws,
                              double X,
                              double Y,
                              double F[2],
                              double K[4],
                              double *fabs_sum,
                              core_err *err)
{
    F[0] = F[1] = 0;
    *fabs_sum = 0;
    K[0] = K[1] = K[2] = K[3] = 0;
    for (size_t p = 0; p < ws->g.pads; p++) {
        core_code rc = pad_equilibrium(ws, p, X, Y, err);
        if (rc != CORE_OK)
            return rc;
        const pad_state *st = &ws->pad[p];
        F[0] += st->q[0];
        F[1] += st->q[1];
        *fabs_sum += fabs(st->q[0]) + fabs(st->q[1]);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                double kij = st->k[i + 3 * j];
                if (!ws->g.lock_pads && st->k[8] > 0)
                    kij -= st->k[i + 6] * st->k[2 + 3 * j] / st->k[8];
                K[i + 2 * j] += kij;
            }
    }
    return CORE_OK;
}

/* The journal equilibrium as a core_newton2 problem: the stiffness comes with every
 * evaluation, so the accepted trial's is the next step's. */
typedef struct tilt_newton {
    core_bearing_tilt_ws *ws;
    double wn, fa;     /* load norm; the pads' force level at the current point */
    double K[4];       /* at the current point */
    double Kn[4], fan; /* at the last trial */
} tilt_newton;

/* judged against the larger of the load and the pads' own force level: preloaded pads push
 * much harder than a light load, and their moment tolerance bounds how well the journal
 * forces can balance */
static int tilt_converged(void *ctx, const double e[2], double rn)
{
    const tilt_newton *p = ctx;
    (void)e;
    return rn <= p->ws->opts.tol * fmax(p->wn, p->fa) || rn == 0;
}

static core_code tilt_stiffness(void *ctx, const double e[2], double K[4], core_err *err)
{
    const tilt_newton *p = ctx;
    (void)e;
    (void)err;
    memcpy(K, p->K, sizeof p->K);
    return CORE_OK;
}

static core_code tilt_force(void *ctx, const double e[2], double F[2], core_err *err)
{
    tilt_newton *p = ctx;
    return journal_eval(p->ws, e[0], e[1], F, p->Kn, &p->fan, err);
}

static void tilt_accept(void *ctx)
{
    tilt_newton *p = ctx;
    memcpy(p->K, p->Kn, sizeof p->K);
    p->fa = p->fan;
}

static const core_newton2_ops tilt_newton_ops = {tilt_converged, tilt_stiffness, tilt_force,
                                                 tilt_accept};

static core_code
equilibrium(core_bearing_tilt_ws *ws, double omega, const double W[2], size_t *iters, core_err *err)
{
    double wn = hypot(W[0], W[1]), m = ws->g.preload;
    double X, Y, F[2], K[4], fa;
    if (ws->have_eq) {
        X = ws->X;
        Y = ws->Y;
        /* ascending speeds: extrapolate the last equilibria in log omega (a closer Newton
         * start, the same converged state); the pads follow by their own tilt predictor */
        core_film_track_predict(&ws->track, omega, 1, &X, &Y);
    } else {
        X = wn > 0 ? 0.3 * (1 - m) * W[0] / wn : 0;
        Y = wn > 0 ? 0.3 * (1 - m) * W[1] / wn : 0;
    }
    core_code rc = journal_eval(ws, X, Y, F, K, &fa, err);
    if (rc == CORE_E_INVALID && err->code == CORE_OK) {
        X = Y = 0;
        for (size_t p = 0; p < ws->g.pads; p++)
            ws->pad[p].d = 0;
        rc = journal_eval(ws, X, Y, F, K, &fa, err);
    }
    if (rc != CORE_OK)
        return rc;
    double scale = wn > 0 ? wn : 1e-300;
    tilt_newton tn = {ws, wn, fa, {K[0], K[1], K[2], K[3]}, {0, 0, 0, 0}, 0};
    double e[2] = {X, Y};
    size_t it = 0;
    core_newton2_status st;
    rc = core_newton2_solve(&tilt_newton_ops, &tn, W, ws->opts.max_iter, e, F, &it, &st, err);
    if (rc != CORE_OK)
        return rc;
    X = e[0];
    Y = e[1];
    if (st == CORE_NEWTON2_MAX_ITER)
        return core_err_set(err, CORE_E_NOCONV, "core_bearing_tilt_solve",
                            "no journal equilibrium within %zu Newton steps (residual %.3g "
                            "of the load)",
                            ws->opts.max_iter, hypot(F[0] + W[0], F[1] + W[1]) / scale);
    if (st == CORE_NEWTON2_STALLED)
        return core_err_set(err, CORE_E_NOCONV, "core_bearing_tilt_solve",
                            "journal Newton step closes the film");
    /* every film still holds its pad's converged state (the accepted evaluation was the
     * last): damping now, once, instead of in every Newton evaluation */
    for (size_t p = 0; p < ws->g.pads; p++) {
        rc = pad_damping(ws, p, err);
        if (rc != CORE_OK)
            return rc;
    }
    ws->X = X;
    ws->Y = Y;
    *iters = it;
    return CORE_OK;
}

core_code core_bearing_tilt_impedance(const core_bearing_tilt_ws *ws,
                                      double w,
                                      double complex z[2][2],
                                      core_err *err)
{
    if (!ws->have_eq || !(w >= 0) || !isfinite(w))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "impedance needs an equilibrium and a finite w >= 0 (w = %g rad/s)", w);
    const core_tilt_geom *g = &ws->g;
    double R = 0.5 * g->diameter, cp = g->clearance;
    double base = cp * ws->p_scale * R * R; /* c p_s R^2 */
    double tr[3] = {1 / cp, 1 / cp, R / cp};
    double wr = w / ws->omega;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            z[i][j] = 0;
    for (size_t p = 0; p < g->pads; p++) {
        const pad_state *st = &ws->pad[p];
        double complex zp[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                zp[i][j] = base * tr[i] * tr[j] * (st->k[i + 3 * j] + I * wr * st->c[i + 3 * j]);
        zp[2][2] -= w * w * g->pad_inertia;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                double complex v = zp[i][j];
                if (!g->lock_pads && cabs(zp[2][2]) > 0)
                    v -= zp[i][2] * zp[2][j] / zp[2][2];
                z[i][j] += v;
            }
    }
    return CORE_OK;
}

core_code core_bearing_tilt_coef(const core_bearing_tilt_ws *ws,
                                 double w,
                                 core_bearing_coef *coef,
                                 core_err *err)
{
    double complex z[2][2];
    if (!(w > 0))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "damping needs an excitation frequency > 0 (got %g rad/s)", w);
    core_code rc = core_bearing_tilt_impedance(ws, w, z, err);
    if (rc != CORE_OK)
        return rc;
    memset(coef, 0, sizeof *coef);
    coef->omega = w;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            coef->k[i][j] = creal(z[i][j]);
            coef->c[i][j] = cimag(z[i][j]) / w;
        }
    return CORE_OK;
}

core_code core_bearing_tilt_fit(const core_bearing_tilt_ws *ws,
                                size_t n_freq,
                                const double *w,
                                core_bearing_coef *coef,
                                core_err *err)
{
    static const double ratios[5] = {0.5, 0.75, 1.0, 1.25, 1.5};
    if (!ws->have_eq)
        return core_err_set(err, CORE_E_INVALID, __func__, "no equilibrium yet");
    if (!w)
        n_freq = 5;
    if (n_freq < 2)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "an added-mass fit needs at least 2 frequencies (got %zu)", n_freq);
    /* normal equations of min sum (Re Z_k - K + w_k^2 M)^2 and min sum (Im Z_k - w_k C)^2 */
    double s0 = 0, s2 = 0, s4 = 0, re0[2][2] = {{0}}, re2[2][2] = {{0}}, im1[2][2] = {{0}};
    for (size_t f = 0; f < n_freq; f++) {
        double wk = w ? w[f] : ratios[f] * ws->omega;
        if (!(wk > 0) || !isfinite(wk))
            return core_err_set(err, CORE_E_INVALID, __func__,
                                "fit frequency %zu must be positive (got %g rad/s)", f, wk);
        double complex z[2][2];
        core_code rc = core_bearing_tilt_impedance(ws, wk, z, err);
        if (rc != CORE_OK)
            return rc;
        s0 += 1;
        s2 += wk * wk;
        s4 += wk * wk * wk * wk;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                re0[i][j] += creal(z[i][j]);
                re2[i][j] += creal(z[i][j]) * wk * wk;
                im1[i][j] += cimag(z[i][j]) * wk;
            }
    }
    double det = s0 * s4 - s2 * s2;
    if (!(det > 1e-12 * s4 * s0))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "fit frequencies must include at least two distinct values");
    memset(coef, 0, sizeof *coef);
    coef->omega = ws->omega;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            /* [s0 -s2; -s2 s4] [K; M] = [re0; -re2] */
            coef->k[i][j] = (s4 * re0[i][j] - s2 * re2[i][j]) / det;
            coef->m[i][j] = (s2 * re0[i][j] - s0 * re2[i][j]) / det;
            coef->c[i][j] = im1[i][j] / s2;
        }
    return CORE_OK;
}

core_code core_bearing_tilt_solve(core_bearing_tilt_ws *ws,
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
    const core_tilt_geom *g = &ws->g;
    double R = 0.5 * g->diameter, cp = g->clearance, eta = g->viscosity;
    double ps = 6 * eta * omega * R * R / (cp * cp), fs = ps * R * R;
    double W[2] = {load[0] / fs, load[1] / fs};
    core_err local;
    core_err_clear(&local);
    size_t iters = 0;
    core_code rc = equilibrium(ws, omega, W, &iters, &local);
    if (rc != CORE_OK) {
        ws->have_eq = 0;
        for (size_t p = 0; p < g->pads; p++)
            ws->pad[p].d = 0;
        if (local.code == CORE_OK)
            core_err_set(&local, CORE_E_NOCONV, "core_bearing_tilt_solve",
                         "films closed in every trial step");
        return core_err_set(err, local.code, local.where, "%s", local.detail);
    }
    if (!ws->have_eq)
        ws->track.n = 0;
    core_film_track_push(&ws->track, omega, ws->X, ws->Y);
    ws->have_eq = 1;
    ws->omega = omega;
    ws->p_scale = ps;
    memset(out, 0, sizeof *out);
    out->omega = omega;
    out->load[0] = load[0];
    out->load[1] = load[1];
    out->ex = ws->X * cp;
    out->ey = ws->Y * cp;
    out->eccentricity_ratio = hypot(ws->X, ws->Y);
    double wn = hypot(load[0], load[1]);
    if (wn > 0 && out->eccentricity_ratio > 0)
        out->attitude = atan2(load[0] * ws->Y - load[1] * ws->X, load[0] * ws->X + load[1] * ws->Y);
    double hmin = INFINITY, pmax = 0, petroff = 0;
    for (size_t p = 0; p < g->pads; p++) {
        if (ws->pad[p].hmin < hmin)
            hmin = ws->pad[p].hmin;
        double pm = core_film_max_pressure(ws->film[p]);
        if (pm > pmax)
            pmax = pm;
        petroff += core_film_petroff(ws->film[p]);
    }
    out->min_film = hmin * cp;
    out->max_pressure = pmax * ps;
    out->power_loss = eta * omega * omega * R * R * R * R / cp * petroff;
    out->iterations = iters;
    return core_bearing_tilt_coef(ws, omega, &out->coef, err);
}

double core_bearing_tilt_pad_tilt(const core_bearing_tilt_ws *ws, size_t p)
{
    if (p >= ws->g.pads || !ws->have_eq)
        return 0;
    return ws->pad[p].d * ws->g.clearance / (0.5 * ws->g.diameter);
}

core_code core_bearing_tilt_pressure(const core_bearing_tilt_ws *ws,
                                     size_t p,
                                     double *out,
                                     size_t ld,
                                     size_t *n_theta_nodes,
                                     size_t *n_z_nodes,
                                     double *theta0,
                                     double *arc,
                                     core_err *err)
{
    if (p >= ws->g.pads || !ws->have_eq)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "no pressure field for pad %zu of %zu (solved %d)", p, ws->g.pads,
                            ws->have_eq);
    if (theta0)
        *theta0 = pivot_angle(ws, p) - ws->g.pivot_offset * ws->g.pad_arc;
    if (arc)
        *arc = ws->g.pad_arc;
    return core_film_pressure_field(ws->film[p], ws->p_scale, out, ld, n_theta_nodes, n_z_nodes,
                                    err);
}
