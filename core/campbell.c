/* core/campbell.c — Campbell sweep, MAC tracking and critical speeds (MODEL §3).
 *
 * run_range stores, per speed, the lowest n_modes + CORE_CAMPBELL_MARGIN modes with shapes, so
 * that a track can follow its mode across the cut of the n_modes lowest. finish (serial, a
 * pure function of the stored per-speed results, hence independent of the split into ranges):
 *  - tracks are the n_modes lowest modes at speed index 0 (fewer when fewer exist there);
 *  - from speed to speed, every (track, mode) pair with MAC(last shape of the track, mode) >=
 *    mac_min is a candidate; candidates are taken greedily best-first by MAC, ties by relative
 *    frequency distance, then by index (deterministic). A track without a match has no mode
 *    there (NaN) and keeps its last shape, so it may resume at a later speed;
 *  - critical speeds: for each track and order k, a sign change of f = wd - k omega between two
 *    consecutive speeds where the track exists is refined by the Illinois method on fresh
 *    eigen-analyses; at an intermediate speed the track's mode is the one of best MAC to
 *    either bracketing step's shape. When no mode reaches mac_min there, the crossing is
 *    located by linear interpolation of the last bracket instead. Every crossing is reported,
 *    whatever the whirl, sorted by speed, then order, then track. */
#include "core/campbell.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/eig_int.h"
#include "core/mem.h"

#define CORE_CAMPBELL_MARGIN   4    /* extra modes stored per speed for tracking */
#define CORE_CAMPBELL_MAC_MIN  0.5  /* default mac_min */
#define CORE_CAMPBELL_CRIT_TOL 1e-9 /* default crit_tol */
#define CORE_CAMPBELL_MAX_IT   100  /* Illinois iterations per crossing */
#define NONE                   ((size_t)-1)

struct core_campbell {
    const core_model *model;
    size_t n_speeds, n_dof, n_nodes, cap;
    double *omegas;
    size_t n_modes, n_orders;
    double *orders;
    double mac_min, crit_tol;
    core_eig_solver requested, solver; /* as asked; resolved (DENSE or BANDED) */
    core_modes *speeds;                /* n_speeds views over the stores below */
    core_mode *mode_store;
    double complex *shape_store;
    double *ratio_store;
    double complex *over_store;
    unsigned char *done; /* speed i has been run (written only by the range owning i) */
    size_t n_tracks;
    size_t *track_mode; /* n_modes x n_speeds: mode index at each speed, or NONE */
    size_t n_crit;
    core_critical_speed *crit;
};

typedef struct pair {
    double mac, dist;
    size_t t, j;
} pair;

void core_campbell_destroy(core_campbell *cb)
{
    if (!cb)
        return;
    core_free(cb->crit);
    core_free(cb->track_mode);
    core_free(cb->done);
    core_free(cb->over_store);
    core_free(cb->ratio_store);
    core_free(cb->shape_store);
    core_free(cb->mode_store);
    core_free(cb->speeds);
    core_free(cb->orders);
    core_free(cb->omegas);
    core_free(cb);
}

core_code core_campbell_create(const core_model *model,
                               const double *omegas,
                               size_t n_speeds,
                               const core_campbell_opts *opts,
                               core_campbell **out,
                               core_err *err)
{
    static const char fn[] = "core_campbell_create";
    if (!out)
        return core_err_set(err, CORE_E_INVALID, fn, "no output pointer");
    *out = NULL;
    if (!model || !omegas || !opts)
        return core_err_set(err, CORE_E_INVALID, fn, "missing argument");
    if (n_speeds == 0)
        return core_err_set(err, CORE_E_INVALID, fn, "a sweep needs at least one speed");
    if (n_speeds > CORE_MAX_SPEEDS)
        return core_err_set(err, CORE_E_LIMIT, fn, "%zu speeds exceed the limit of %d", n_speeds,
                            CORE_MAX_SPEEDS);
    for (size_t i = 0; i < n_speeds; i++) {
        if (!isfinite(omegas[i]))
            return core_err_set(err, CORE_E_INVALID, fn, "speed %zu is not finite", i);
        if (i > 0 && !(omegas[i] > omegas[i - 1]))
            return core_err_set(err, CORE_E_INVALID, fn, "speeds must be strictly ascending");
    }
    size_t n_dof = core_model_n_dof(model), n_nodes = core_model_n_nodes(model);
    if (opts->n_modes == 0 || opts->n_modes > 2 * n_dof)
        return core_err_set(err, CORE_E_INVALID, "n_modes", "n_modes must be in [1, %zu]",
                            2 * n_dof);
    if (opts->n_orders && !opts->orders)
        return core_err_set(err, CORE_E_INVALID, fn, "orders are missing");
    for (size_t k = 0; k < opts->n_orders; k++)
        if (!isfinite(opts->orders[k]) || !(opts->orders[k] > 0))
            return core_err_set(err, CORE_E_INVALID, fn, "order %zu must be > 0", k);
    if (!(opts->mac_min >= 0 && opts->mac_min <= 1))
        return core_err_set(err, CORE_E_INVALID, fn, "mac_min must be in [0, 1]");
    if (!(opts->crit_tol >= 0 && opts->crit_tol < 1))
        return core_err_set(err, CORE_E_INVALID, fn, "crit_tol must be in [0, 1)");
    size_t cap = opts->n_modes + CORE_CAMPBELL_MARGIN;
    size_t per = cap * n_dof;
    if (n_dof == 0 || per / cap != n_dof || per > SIZE_MAX / 32 / n_speeds)
        return core_err_set(err, CORE_E_LIMIT, fn, "the sweep is too large to store");

    core_campbell *cb = core_calloc(1, sizeof *cb);
    if (!cb)
        return core_err_set(err, CORE_E_NOMEM, fn, "out of memory");
    cb->model = model;
    cb->n_speeds = n_speeds;
    cb->n_dof = n_dof;
    cb->n_nodes = n_nodes;
    cb->cap = cap;
    cb->n_modes = opts->n_modes;
    cb->n_orders = opts->n_orders;
    cb->mac_min = opts->mac_min > 0 ? opts->mac_min : CORE_CAMPBELL_MAC_MIN;
    cb->crit_tol = opts->crit_tol > 0 ? opts->crit_tol : CORE_CAMPBELL_CRIT_TOL;
    cb->requested = CORE_EIG_AUTO;
    cb->solver = core_eig_solver_auto(model, CORE_EIG_AUTO);
    cb->omegas = core_malloc(n_speeds * sizeof *cb->omegas);
    cb->orders = core_malloc(opts->n_orders * sizeof *cb->orders);
    cb->speeds = core_calloc(n_speeds, sizeof *cb->speeds);
    cb->mode_store = core_calloc(n_speeds * cap, sizeof *cb->mode_store);
    cb->shape_store = core_calloc(n_speeds * per, sizeof *cb->shape_store);
    cb->ratio_store = core_calloc(n_speeds * cap * n_nodes, sizeof *cb->ratio_store);
    cb->over_store = core_calloc(n_speeds * 2 * n_dof, sizeof *cb->over_store);
    cb->done = core_calloc(n_speeds, 1);
    cb->track_mode = core_malloc(opts->n_modes * n_speeds * sizeof *cb->track_mode);
    if (!cb->omegas || !cb->orders || !cb->speeds || !cb->mode_store || !cb->shape_store ||
        !cb->ratio_store || !cb->over_store || !cb->done || !cb->track_mode) {
        core_campbell_destroy(cb);
        return core_err_set(err, CORE_E_NOMEM, fn, "out of memory for %zu speeds", n_speeds);
    }
    memcpy(cb->omegas, omegas, n_speeds * sizeof *omegas);
    if (opts->n_orders)
        memcpy(cb->orders, opts->orders, opts->n_orders * sizeof *cb->orders);
    for (size_t i = 0; i < n_speeds; i++)
        core_modes_bind(&cb->speeds[i], n_dof, n_nodes, cap, cb->mode_store + i * cap,
                        cb->shape_store + i * per, cb->ratio_store + i * cap * n_nodes,
                        cb->over_store + i * 2 * n_dof);
    *out = cb;
    return CORE_OK;
}

/* Pass a local error on to err (first error wins there too). */
static core_code pass_err(core_err *err, const core_err *local)
{
    return core_err_set(err, local->code, local->where, "%s", local->detail);
}

core_code core_campbell_run_range(
    core_campbell *cb, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    static const char fn[] = "core_campbell_run_range";
    if (!cb)
        return core_err_set(err, CORE_E_INVALID, fn, "no sweep");
    if (i0 > i1 || i1 > cb->n_speeds)
        return core_err_set(err, CORE_E_DIM, fn, "range [%zu, %zu) outside [0, %zu)", i0, i1,
                            cb->n_speeds);
    core_err le;
    core_err_clear(&le);
    core_code rc = CORE_OK;
    core_eig_ws *ws = core_eig_ws_create_solver(cb->model, cb->requested, &le);
    if (!ws) {
        rc = pass_err(err, &le);
        goto out;
    }
    for (size_t i = i0; i < i1; i++) {
        cb->done[i] = 0;
        rc = core_eig_modes(cb->model, cb->omegas[i], ws, &cb->speeds[i], &le);
        if (rc != CORE_OK) {
            pass_err(err, &le);
            goto out;
        }
        cb->done[i] = 1;
        if (progress && progress(ctx, (double)(i - i0 + 1) / (double)(i1 - i0))) {
            rc = core_err_set(err, CORE_E_CANCELLED, fn, "cancelled at speed %zu", i);
            goto out;
        }
    }
out:
    core_eig_ws_destroy(ws);
    return rc;
}

int core_campbell_speed_done(const core_campbell *cb, size_t speed)
{
    return cb && speed < cb->n_speeds && cb->done[speed];
}

core_code
core_campbell_import_speed(core_campbell *cb, size_t speed, const core_modes *src, core_err *err)
{
    static const char fn[] = "core_campbell_import_speed";
    if (!cb || !src)
        return core_err_set(err, CORE_E_INVALID, fn, "missing argument");
    if (speed >= cb->n_speeds)
        return core_err_set(err, CORE_E_DIM, fn, "speed %zu outside [0, %zu)", speed, cb->n_speeds);
    if (src->n_overdamped > 2 * cb->n_dof)
        return core_err_set(err, CORE_E_DIM, fn, "%zu overdamped roots exceed %zu",
                            src->n_overdamped, 2 * cb->n_dof);
    core_code rc = core_modes_copy(&cb->speeds[speed], src, err);
    if (rc == CORE_OK)
        cb->done[speed] = 1;
    return rc;
}

static int cmp_pair(const void *pa, const void *pb)
{
    const pair *a = pa, *b = pb;
    if (a->mac != b->mac)
        return a->mac > b->mac ? -1 : 1;
    if (a->dist != b->dist)
        return a->dist < b->dist ? -1 : 1;
    if (a->t != b->t)
        return a->t < b->t ? -1 : 1;
    return a->j < b->j ? -1 : (a->j > b->j);
}

static int cmp_crit(const void *pa, const void *pb)
{
    const core_critical_speed *a = pa, *b = pb;
    if (a->omega != b->omega)
        return a->omega < b->omega ? -1 : 1;
    if (a->order != b->order)
        return a->order < b->order ? -1 : 1;
    return a->track < b->track ? -1 : (a->track > b->track);
}

static const core_mode *track_at(const core_campbell *cb, size_t t, size_t s)
{
    size_t j = cb->track_mode[t * cb->n_speeds + s];
    return j == NONE ? NULL : &cb->speeds[s].modes[j];
}

/* The track's mode at spin w: the mode of best MAC to shape a or b (a^H a = na, b^H b = nb,
 * core_mac_norm) among the lowest `want`
 * (the lowest cb->cap when none of those reaches mac_min); NULL when below mac_min (or on a
 * solver failure, reported through *rc). The lowest `want` first: a crossing's track is
 * usually among the lowest few modes, and the banded solver's cost grows with the modes asked
 * (the 11 refinement solves of bench/bench_eig.c's sweep at 128 elements were ~10 % of it
 * with all 12). The dense solver computes every root whatever `want`, so its modes, and the
 * crossings found, are the same bits either way (core/eig.c select_modes). */
static const core_mode *follow(const core_campbell *cb,
                               double w,
                               const double complex *a,
                               const double complex *b,
                               double na,
                               double nb,
                               size_t want,
                               core_eig_ws *ws,
                               core_modes *tmp,
                               core_code *rc,
                               core_err *err)
{
    for (;;) {
        core_modes view; /* the first `want` slots of tmp */
        core_modes_bind(&view, tmp->n_dof, tmp->n_nodes, want, tmp->modes, tmp->modes[0].shape,
                        tmp->modes[0].node_whirl_ratio, tmp->overdamped);
        *rc = core_eig_modes(cb->model, w, ws, &view, err);
        if (*rc != CORE_OK)
            return NULL;
        const core_mode *best = NULL;
        double best_mac = -1;
        for (size_t j = 0; j < view.n_modes; j++) {
            const double complex *x = tmp->modes[j].shape;
            double nx = core_mac_norm(cb->n_dof, x);
            double ma = core_mac_normed(cb->n_dof, a, x, na, nx);
            double mb = core_mac_normed(cb->n_dof, b, x, nb, nx);
            double m = ma > mb ? ma : mb;
            if (m > best_mac) {
                best_mac = m;
                best = &tmp->modes[j];
            }
        }
        if (best_mac >= cb->mac_min)
            return best;
        if (want >= tmp->max_modes)
            return NULL;
        want = tmp->max_modes;
    }
}

/* Refine the crossing of track t with order k in [omega_s, omega_s+1] (Illinois). */
static core_code locate(const core_campbell *cb,
                        size_t t,
                        double k,
                        size_t s,
                        core_eig_ws *ws,
                        core_modes *tmp,
                        core_critical_speed *out,
                        core_err *err)
{
    const core_mode *ml = track_at(cb, t, s), *mr = track_at(cb, t, s + 1);
    double a = cb->omegas[s], b = cb->omegas[s + 1];
    double fa = ml->wd - k * a, fb = mr->wd - k * b;
    double za = ml->zeta, zb = mr->zeta, zc = NAN;
    core_whirl wa = ml->whirl, wb = mr->whirl;
    out->order = k;
    out->track = t;
    if (fb == 0) {
        out->omega = b;
        out->wd = k * b;
        out->whirl = wb;
        out->zeta = zb;
        return CORE_OK;
    }
    double c = b, c_prev = a;
    core_whirl wc = wb;
    int linear_only = 0;
    /* the track's modes at both ends are the jl-th and jr-th lowest: ask for two beyond */
    size_t jl = cb->track_mode[t * cb->n_speeds + s], jr = cb->track_mode[t * cb->n_speeds + s + 1];
    size_t want = (jl > jr ? jl : jr) + 3;
    if (want > tmp->max_modes)
        want = tmp->max_modes;
    double nl = core_mac_norm(cb->n_dof, ml->shape), nr = core_mac_norm(cb->n_dof, mr->shape);
    for (int it = 0; it < CORE_CAMPBELL_MAX_IT; it++) {
        c = b - fb * (b - a) / (fb - fa);
        if (fabs(b - a) <= cb->crit_tol * fabs(c) ||
            fabs(c - c_prev) <= 0.1 * cb->crit_tol * fabs(c))
            break;
        c_prev = c;
        core_code rc;
        const core_mode *mc = follow(cb, c, ml->shape, mr->shape, nl, nr, want, ws, tmp, &rc, err);
        if (rc != CORE_OK)
            return rc;
        if (!mc) {
            linear_only = 1;
            break;
        }
        double fc = mc->wd - k * c;
        wc = mc->whirl;
        if (fc == 0) {
            zc = mc->zeta;
            break;
        }
        if ((fc > 0) != (fb > 0)) {
            a = b;
            fa = fb;
            wa = wb;
            za = zb;
        } else
            fa *= 0.5; /* Illinois: halve the retained end's value, no stagnation */
        b = c;
        fb = fc;
        wb = wc;
        zb = mc->zeta;
    }
    if (linear_only)
        wc = fabs(fa) < fabs(fb) ? wa : wb;
    /* the damping ratio at the crossing: the last solve's when it sits there, else linear in
     * speed across the final bracket (tolerance-sized, unless following the mode failed) */
    if (isnan(zc))
        zc = b != a ? za + (zb - za) * (c - a) / (b - a) : zb;
    out->omega = c;
    out->wd = k * c;
    out->whirl = wc;
    out->zeta = zc;
    return CORE_OK;
}

core_code core_campbell_finish(core_campbell *cb, core_err *err)
{
    static const char fn[] = "core_campbell_finish";
    if (!cb)
        return core_err_set(err, CORE_E_INVALID, fn, "no sweep");
    for (size_t i = 0; i < cb->n_speeds; i++)
        if (!cb->done[i])
            return core_err_set(err, CORE_E_INVALID, fn, "speed %zu has not been run", i);
    core_free(cb->crit);
    cb->crit = NULL;
    cb->n_crit = 0;
    cb->n_tracks = 0;

    core_code rc = CORE_OK;
    core_err le;
    core_err_clear(&le);
    size_t ns = cb->n_speeds, nt = cb->speeds[0].n_modes;
    if (nt > cb->n_modes)
        nt = cb->n_modes;
    pair *pairs = core_malloc(cb->n_modes * cb->cap * sizeof *pairs);
    size_t *ref = core_malloc(2 * cb->n_modes * sizeof *ref); /* last speed, mode of a track */
    unsigned char *used = core_malloc(cb->cap);
    double *norm = core_malloc(ns * cb->cap * sizeof *norm); /* a^H a of each stored shape */
    core_eig_ws *ws = NULL;
    core_modes *tmp = NULL;
    if (!pairs || !ref || !used || !norm) {
        rc = core_err_set(err, CORE_E_NOMEM, fn, "out of memory");
        goto out;
    }
    for (size_t s = 0; s < ns; s++)
        for (size_t j = 0; j < cb->speeds[s].n_modes; j++)
            norm[s * cb->cap + j] = core_mac_norm(cb->n_dof, cb->speeds[s].modes[j].shape);
    for (size_t t = 0; t < nt; t++) {
        cb->track_mode[t * ns] = t;
        ref[2 * t] = 0;
        ref[2 * t + 1] = t;
    }
    for (size_t s = 1; s < ns; s++) {
        const core_modes *cur = &cb->speeds[s];
        size_t np = 0;
        for (size_t t = 0; t < nt; t++) {
            cb->track_mode[t * ns + s] = NONE;
            const core_mode *r = &cb->speeds[ref[2 * t]].modes[ref[2 * t + 1]];
            double nr = norm[ref[2 * t] * cb->cap + ref[2 * t + 1]];
            for (size_t j = 0; j < cur->n_modes; j++) {
                double mac = core_mac_normed(cb->n_dof, r->shape, cur->modes[j].shape, nr,
                                             norm[s * cb->cap + j]);
                if (!(mac >= cb->mac_min))
                    continue;
                pairs[np].mac = mac;
                pairs[np].dist = fabs(cur->modes[j].wd - r->wd) / r->wd;
                pairs[np].t = t;
                pairs[np].j = j;
                np++;
            }
        }
        qsort(pairs, np, sizeof *pairs, cmp_pair);
        memset(used, 0, cb->cap);
        for (size_t p = 0; p < np; p++) {
            size_t t = pairs[p].t, j = pairs[p].j;
            if (used[j] || cb->track_mode[t * ns + s] != NONE)
                continue;
            used[j] = 1;
            cb->track_mode[t * ns + s] = j;
            ref[2 * t] = s;
            ref[2 * t + 1] = j;
        }
    }
    cb->n_tracks = nt;

    /* critical speeds: count the bracketed sign changes, then refine each */
    size_t n_crit = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            if (n_crit == 0)
                break;
            cb->crit = core_calloc(n_crit, sizeof *cb->crit);
            ws = core_eig_ws_create_solver(cb->model, cb->requested, &le);
            tmp = core_modes_create(cb->n_dof, cb->n_nodes, cb->cap, &le);
            if (!cb->crit || !ws || !tmp) {
                rc = le.code != CORE_OK ? pass_err(err, &le)
                                        : core_err_set(err, CORE_E_NOMEM, fn, "out of memory");
                goto out;
            }
        }
        size_t c = 0;
        for (size_t t = 0; t < nt; t++)
            for (size_t k = 0; k < cb->n_orders; k++)
                for (size_t s = 0; s + 1 < ns; s++) {
                    const core_mode *ml = track_at(cb, t, s), *mr = track_at(cb, t, s + 1);
                    if (!ml || !mr)
                        continue;
                    double ord = cb->orders[k];
                    double f0 = ml->wd - ord * cb->omegas[s], f1 = mr->wd - ord * cb->omegas[s + 1];
                    if (!((f0 > 0 && f1 <= 0) || (f0 < 0 && f1 >= 0)))
                        continue;
                    if (pass == 1) {
                        rc = locate(cb, t, ord, s, ws, tmp, &cb->crit[c], &le);
                        if (rc != CORE_OK) {
                            pass_err(err, &le);
                            goto out;
                        }
                    }
                    c++;
                }
        n_crit = c;
    }
    if (cb->crit) {
        qsort(cb->crit, n_crit, sizeof *cb->crit, cmp_crit);
        cb->n_crit = n_crit;
    }
out:
    if (rc != CORE_OK) {
        core_free(cb->crit);
        cb->crit = NULL;
        cb->n_crit = 0;
        cb->n_tracks = 0;
    }
    core_modes_destroy(tmp);
    core_eig_ws_destroy(ws);
    core_free(norm);
    core_free(used);
    core_free(ref);
    core_free(pairs);
    return rc;
}

core_code core_campbell_set_solver(core_campbell *cb, core_eig_solver solver, core_err *err)
{
    if (!cb || (solver != CORE_EIG_AUTO && solver != CORE_EIG_DENSE && solver != CORE_EIG_BANDED))
        return core_err_set(err, CORE_E_INVALID, "core_campbell_set_solver", "unknown solver");
    cb->requested = solver;
    cb->solver = core_eig_solver_auto(cb->model, solver);
    return CORE_OK;
}

core_eig_solver core_campbell_solver(const core_campbell *cb)
{
    return cb->solver;
}

size_t core_campbell_n_speeds(const core_campbell *cb)
{
    return cb->n_speeds;
}

double core_campbell_omega(const core_campbell *cb, size_t speed)
{
    return speed < cb->n_speeds ? cb->omegas[speed] : NAN;
}

size_t core_campbell_n_tracks(const core_campbell *cb)
{
    return cb->n_tracks;
}

static const core_mode *mode_of(const core_campbell *cb, size_t track, size_t speed)
{
    if (track >= cb->n_tracks || speed >= cb->n_speeds)
        return NULL;
    return track_at(cb, track, speed);
}

double core_campbell_wd(const core_campbell *cb, size_t track, size_t speed)
{
    const core_mode *m = mode_of(cb, track, speed);
    return m ? m->wd : NAN;
}

double core_campbell_wn(const core_campbell *cb, size_t track, size_t speed)
{
    const core_mode *m = mode_of(cb, track, speed);
    return m ? m->wn : NAN;
}

double core_campbell_zeta(const core_campbell *cb, size_t track, size_t speed)
{
    const core_mode *m = mode_of(cb, track, speed);
    return m ? m->zeta : NAN;
}

core_whirl core_campbell_whirl(const core_campbell *cb, size_t track, size_t speed)
{
    const core_mode *m = mode_of(cb, track, speed);
    return m ? m->whirl : CORE_WHIRL_MIXED;
}

const core_modes *core_campbell_modes_at(const core_campbell *cb, size_t speed)
{
    return speed < cb->n_speeds ? &cb->speeds[speed] : NULL;
}

size_t core_campbell_track_mode(const core_campbell *cb, size_t track, size_t speed)
{
    if (track >= cb->n_tracks || speed >= cb->n_speeds)
        return NONE;
    return cb->track_mode[track * cb->n_speeds + speed];
}

size_t core_campbell_n_critical(const core_campbell *cb)
{
    return cb->n_crit;
}

const core_critical_speed *core_campbell_critical(const core_campbell *cb, size_t i)
{
    return i < cb->n_crit ? &cb->crit[i] : NULL;
}
