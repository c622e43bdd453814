/* core/bearing_load.c — static loads of guide bearings from the rotor's stationary point
 * (core/bearing_load.h).
 *
 * The workspace owns one FE model of its working unit (made on the first solve with
 * static-load bearings, never shared), a static workspace and result for it: every
 * fixed-point iteration updates the bearings' constant coefficients in that model
 * (core_model_set_bearing_coef) and solves for the stationary point alone
 * (core_static_solve_point, no eigen-analysis), so nothing is allocated per iteration (STYLE
 * O4). */
#include "core/bearing_load.h"

#include <math.h>
#include <string.h>

#include "core/fe.h"
#include "core/mem.h"
#include "core/static.h"

struct core_bearing_load_ws {
    const core_unit *unit; /* borrowed */
    core_unit u;           /* the unit with bearings = brg */
    core_bearing *brg;     /* working copy: geometry bearings get constant coefficients */
    size_t nb;
    double *load;     /* 2 per bearing: loads of the current iterate (static-load bearings) */
    double *next;     /* 2 per bearing: reactions of the static solution */
    double *hist;     /* 2 x 2 per bearing: converged loads of the last two solves (hist + 2 nb:
                         the newer), for the warm-start extrapolation */
    double hist_w[2]; /* their speeds, rad/s */
    size_t n_hist;    /* entries held, <= 2 */
    /* made on the first solve, reused: the model of u (owned here alone, its bearing
     * coefficients updated in place), its static workspace and result, a K scratch in band
     * storage (core/fe.h core_model_assemble_band: O(n kd), issue 12) and the band order */
    core_model *model;
    core_static_ws *sws;
    core_static_result *sr;
    double *K;
    size_t *pos;
};

int core_bearing_load_from_static(const core_unit *unit, size_t b)
{
    return unit && b < unit->n_bearings && unit->bearings[b].geometry &&
           unit->bearings[b].geometry->load_from_static;
}

core_bearing_load_ws *core_bearing_load_ws_create(const core_unit *unit, core_err *err)
{
    if (!unit || unit->n_bearings == 0 || !unit->bearings) {
        core_err_set(err, CORE_E_INVALID, __func__, "The unit has no bearings.");
        return NULL;
    }
    core_bearing_load_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->unit = unit;
    ws->nb = unit->n_bearings;
    ws->brg = core_malloc(ws->nb * sizeof *ws->brg);
    ws->load = core_calloc(2 * ws->nb, sizeof *ws->load);
    ws->next = core_calloc(2 * ws->nb, sizeof *ws->next);
    ws->hist = core_calloc(4 * ws->nb, sizeof *ws->hist);
    if (!ws->brg || !ws->load || !ws->next || !ws->hist)
        goto nomem;
    memcpy(ws->brg, unit->bearings, ws->nb * sizeof *ws->brg);
    for (size_t b = 0; b < ws->nb; b++) {
        if (!ws->brg[b].geometry)
            continue;
        /* computed coefficients enter as constants (set before each static solve) */
        ws->brg[b].n_table = 0;
        ws->brg[b].table = NULL;
        memset(&ws->brg[b].coef, 0, sizeof ws->brg[b].coef);
    }
    ws->u = *unit;
    ws->u.bearings = ws->brg;
    return ws;
nomem:
    core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory for the bearing-load workspace.");
    core_bearing_load_ws_destroy(ws);
    return NULL;
}

void core_bearing_load_ws_destroy(core_bearing_load_ws *ws)
{
    if (!ws)
        return;
    core_free(ws->pos);
    core_free(ws->K);
    core_static_result_destroy(ws->sr);
    core_static_ws_destroy(ws->sws);
    core_model_destroy(ws->model);
    core_free(ws->hist);
    core_free(ws->next);
    core_free(ws->load);
    core_free(ws->brg);
    core_free(ws);
}

/* Bearing b's name for messages. */
static const char *brg_name(const core_bearing_load_ws *ws, size_t b, char *buf, size_t n)
{
    if (ws->brg[b].name[0])
        return ws->brg[b].name;
    /* as api_component_name: 1-based */
    size_t i = b + 1, len = 0;
    char digits[24];
    do {
        digits[len++] = (char)('0' + (char)(i % 10));
        i /= 10;
    } while (i > 0 && len < sizeof digits);
    static const char prefix[] = "bearing ";
    size_t p = 0;
    for (; prefix[p] && p + 1 < n; p++)
        buf[p] = prefix[p];
    while (len > 0 && p + 1 < n)
        buf[p++] = digits[--len];
    buf[p] = '\0';
    return buf;
}

/* The model of the working unit, its static workspace and result and a K scratch, made on
 * the first solve (so a unit the model refuses fails there, as the static problem). */
static core_code make_static(core_bearing_load_ws *ws, core_err *err)
{
    if (ws->model)
        return CORE_OK;
    core_code rc = core_model_create(&ws->u, &ws->model, err);
    if (rc != CORE_OK)
        return rc;
    size_t n = core_model_n_dof(ws->model);
    ws->sws = core_static_ws_create(ws->model, err);
    ws->sr = ws->sws ? core_static_result_create(ws->model, 1, err) : NULL;
    if (!ws->sr) {
        rc = err && err->code ? err->code : CORE_E_NOMEM;
        goto fail;
    }
    size_t ld = 2 * core_model_band_kd(ws->model) + 1;
    ws->K = core_malloc(ld * n * sizeof *ws->K);
    ws->pos = core_malloc(n * sizeof *ws->pos);
    if (!ws->K || !ws->pos) {
        rc = core_err_set(err, CORE_E_NOMEM, "core_bearing_load_solve",
                          "Out of memory for the stiffness matrix.");
        goto fail;
    }
    return CORE_OK;
fail:
    core_free(ws->pos);
    core_free(ws->K);
    core_static_result_destroy(ws->sr);
    core_static_ws_destroy(ws->sws);
    core_model_destroy(ws->model);
    ws->pos = NULL;
    ws->K = NULL;
    ws->sr = NULL;
    ws->sws = NULL;
    ws->model = NULL;
    return rc;
}

/* Bearing b's coefficients (the working copy's) into the workspace's model. */
static core_code set_coef(core_bearing_load_ws *ws, size_t b, core_err *err)
{
    if (!ws->model)
        return CORE_OK; /* no static problem (no static-load bearing) */
    core_err local;
    core_err_clear(&local);
    if (core_model_set_bearing_coef(ws->model, b, &ws->brg[b].coef, &local) == CORE_OK)
        return CORE_OK;
    char nm[CORE_NAME_MAX];
    return core_err_set(err, CORE_E_INVALID, brg_name(ws, b, nm, sizeof nm),
                        "A bearing coefficient is not finite.");
}

/* Bearing reactions (2 per bearing, force the journal puts on the bearing) of the stationary
 * point of the workspace's model (the working unit's coefficients) at omega. With kmax != NULL
 * only the largest translational diagonal entry of the assembled K is returned there (no
 * static solve). The model is this workspace's own (never shared), so its bearing
 * coefficients are updated in place rather than a model built per iteration (STYLE O4); the
 * stationary point is all that is used, so the linearization's modes are skipped. */
static core_code static_reactions(
    core_bearing_load_ws *ws, double omega, double *reaction, double *kmax, core_err *err)
{
    core_model *model = ws->model;
    if (kmax) {
        size_t nn = core_model_n_nodes(model);
        core_code rc = core_model_assemble_band(model, omega, NULL, NULL, NULL, ws->K, err);
        if (rc != CORE_OK)
            return rc;
        size_t kd = core_model_band_kd(model), ld = 2 * kd + 1;
        core_model_band_order(model, ws->pos);
        double m = 0;
        for (size_t node = 0; node < nn; node++)
            for (int d = CORE_DOF_X; d <= CORE_DOF_Y; d++) {
                size_t i = core_dof(node, d);
                m = fmax(m, fabs(ws->K[kd + ws->pos[i] * ld]));
            }
        *kmax = m;
        return CORE_OK;
    }
    core_static_result *sr = ws->sr;
    core_code rc = core_static_solve_point(model, omega, NULL, NULL, ws->sws, NULL, NULL, sr, err);
    if (rc != CORE_OK)
        return rc;
    if (!sr->found)
        return core_err_set(err, CORE_E_NOCONV, "core_bearing_load_solve",
                            "The rotor has no stationary point at %g rad/s (load factor %.4g "
                            "reached), so the bearings' static loads are undefined.",
                            omega, sr->load_factor);
    memcpy(reaction, sr->bearing_load, 2 * ws->nb * sizeof *reaction);
    return CORE_OK;
}

/* The load bearing b is solved at: L raised to its minimum force along its own direction
 * (header), lmax = the largest static load of any static-load bearing. */
static void floored(const core_bearing_geom *g, double lmax, const double L[2], double out[2])
{
    double mf = g->load_min_force;
    if (mf < 0)
        mf = g->kind == CORE_BEARING_KIND_TILT ? 0.0 : CORE_BEARING_LOAD_MIN_REL * lmax;
    double n = hypot(L[0], L[1]);
    out[0] = L[0];
    out[1] = L[1];
    if (n >= mf)
        return;
    if (n > 0) {
        out[0] = L[0] * (mf / n);
        out[1] = L[1] * (mf / n);
    } else {
        out[0] = mf; /* no direction to keep: +x */
        out[1] = 0.0;
    }
}

/* Solve bearing b at load (static-load bearings) or at its load law; set its coefficients in
 * the working unit. err names the bearing. */
static core_code solve_one(core_bearing_load_ws *ws,
                           core_bearing_eval *ev,
                           size_t b,
                           double omega,
                           const double *load,
                           int added_mass,
                           core_bearing_result *res,
                           int *clamped,
                           core_err *err)
{
    core_err local;
    core_err_clear(&local);
    int cl = 0;
    core_code rc = load
                       ? core_bearing_eval_solve_load(ev, omega, load, added_mass, res, &cl, &local)
                       : core_bearing_eval_solve(ev, omega, added_mass, res, &cl, &local);
    if (clamped)
        clamped[b] = cl;
    if (rc != CORE_OK) {
        char nm[CORE_NAME_MAX];
        return core_err_set(err, rc, brg_name(ws, b, nm, sizeof nm), "%s", local.detail);
    }
    ws->brg[b].coef = res->coef;
    return set_coef(ws, b, err);
}

core_code core_bearing_load_solve(core_bearing_load_ws *ws,
                                  core_bearing_eval *const *ev,
                                  double omega,
                                  int warm,
                                  int added_mass,
                                  const core_bearing_load_params *par,
                                  core_bearing_result *res,
                                  int *clamped,
                                  size_t *iterations,
                                  size_t *bad,
                                  core_err *err)
{
    if (iterations)
        *iterations = 0;
    if (!ws || !ev || !res)
        return core_err_set(err, CORE_E_INVALID, __func__, "No workspace, evaluators or results.");
    size_t nb = ws->nb;
    if (bad)
        *bad = nb;
    if (!isfinite(omega) || omega < 0)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "The speed must be finite and >= 0 (got %g rad/s).", omega);
    double tol = par && par->tol > 0 ? par->tol : CORE_BEARING_LOAD_TOL;
    size_t max_iter = par && par->max_iter > 0 ? par->max_iter : CORE_BEARING_LOAD_MAX_ITER;
    const core_unit *u = ws->unit;
    size_t n_static = 0;
    for (size_t b = 0; b < nb; b++) {
        if (!u->bearings[b].geometry)
            continue;
        if (!ev[b])
            return core_err_set(err, CORE_E_INVALID, __func__,
                                "Geometry bearing %zu has no evaluator.", b);
        n_static += core_bearing_load_from_static(u, b) != 0;
    }
    core_code rc = n_static ? make_static(ws, err) : CORE_OK;
    if (rc != CORE_OK)
        return rc;
    /* bearings with a load law: once, synchronous (refitted at the end with added mass) */
    for (size_t b = 0; b < nb && rc == CORE_OK; b++)
        if (u->bearings[b].geometry && !core_bearing_load_from_static(u, b)) {
            rc = solve_one(ws, ev[b], b, omega, NULL, n_static ? 0 : added_mass, &res[b], clamped,
                           err);
            if (rc != CORE_OK && bad)
                *bad = b;
        }
    if (rc != CORE_OK || n_static == 0)
        return rc;
    /* start loads: the caller's (warm), else the reactions with rigid static-load bearings */
    if (warm) {
        /* continuing the last two converged speeds (by at most twice their spacing): the
         * loads extrapolated linearly in speed, a closer start than the last row's */
        double t = 0;
        if (ws->n_hist == 2 && omega > ws->hist_w[1] &&
            omega - ws->hist_w[1] <= 2 * (ws->hist_w[1] - ws->hist_w[0]))
            t = (omega - ws->hist_w[1]) / (ws->hist_w[1] - ws->hist_w[0]);
        const double *h0 = ws->hist, *h1 = ws->hist + 2 * nb;
        for (size_t b = 0; b < nb; b++)
            if (core_bearing_load_from_static(u, b))
                for (int i = 0; i < 2; i++)
                    ws->load[2 * b + (size_t)i] =
                        res[b].load[i] + t * (h1[2 * b + (size_t)i] - h0[2 * b + (size_t)i]);
    } else {
        for (size_t b = 0; b < nb; b++)
            if (core_bearing_load_from_static(u, b)) {
                memset(&ws->brg[b].coef, 0, sizeof ws->brg[b].coef);
                rc = set_coef(ws, b, err);
                if (rc != CORE_OK)
                    return rc;
            }
        double kmax = 0;
        rc = static_reactions(ws, omega, NULL, &kmax, err);
        if (rc != CORE_OK)
            return rc;
        double kr = CORE_BEARING_LOAD_RIGID * (kmax > 0 ? kmax : 1.0);
        for (size_t b = 0; b < nb; b++)
            if (core_bearing_load_from_static(u, b)) {
                ws->brg[b].coef.k[0][0] = kr;
                ws->brg[b].coef.k[1][1] = kr;
                rc = set_coef(ws, b, err);
                if (rc != CORE_OK)
                    return rc;
            }
        rc = static_reactions(ws, omega, ws->load, NULL, err);
        if (rc != CORE_OK)
            return rc;
    }
    /* plain substitution (relax 1) while the load change shrinks; a growing change (a film
     * whose stiffness rises steeply with load can make the map expansive) halves the step
     * L += relax (L' - L), down to CORE_BEARING_LOAD_MIN_RELAX: the fixed point is the same */
    double relax = 1.0, prev_diff = INFINITY;
    for (size_t it = 1;; it++) {
        double lmax = 0;
        for (size_t b = 0; b < nb; b++)
            if (core_bearing_load_from_static(u, b))
                lmax = fmax(lmax, hypot(ws->load[2 * b], ws->load[2 * b + 1]));
        /* coefficients at the current loads, then the rotor's reactions with them */
        for (size_t b = 0; b < nb; b++) {
            if (!core_bearing_load_from_static(u, b))
                continue;
            double L[2];
            const core_bearing_geom *g = u->bearings[b].geometry;
            floored(g, lmax, &ws->load[2 * b], L);
            if (g->kind == CORE_BEARING_KIND_PLAIN && L[0] == 0 && L[1] == 0) {
                /* an unloaded plain film has no pressure, hence no stiffness at all */
                char buf[CORE_NAME_MAX];
                const char *nm = brg_name(ws, b, buf, sizeof buf);
                if (bad)
                    *bad = b;
                return core_err_set(
                    err, CORE_E_INVALID, nm,
                    "Plain bearing '%s' carries no static load at %g rad/s (nothing "
                    "loads the rotor laterally) and an unloaded plain film has no "
                    "stiffness: give the load a min_force.",
                    nm, omega);
            }
            rc = solve_one(ws, ev[b], b, omega, L, 0, &res[b], clamped, err);
            if (rc != CORE_OK) {
                if (bad)
                    *bad = b;
                return rc;
            }
        }
        rc = static_reactions(ws, omega, ws->next, NULL, err);
        if (rc != CORE_OK)
            return rc;
        double diff = 0, scale = 0;
        size_t worst = nb;
        for (size_t b = 0; b < nb; b++) {
            if (!core_bearing_load_from_static(u, b))
                continue;
            double d =
                hypot(ws->next[2 * b] - ws->load[2 * b], ws->next[2 * b + 1] - ws->load[2 * b + 1]);
            if (worst == nb || d > diff) {
                diff = d;
                worst = b;
            }
            scale = fmax(scale, hypot(ws->next[2 * b], ws->next[2 * b + 1]));
        }
        if (iterations)
            *iterations = it;
        if (diff <= tol * scale)
            break; /* res[] holds the coefficients at the loads that reproduce themselves */
        if (it >= max_iter) {
            char buf[CORE_NAME_MAX];
            const char *nm = brg_name(ws, worst, buf, sizeof buf);
            if (bad)
                *bad = worst;
            return core_err_set(err, CORE_E_NOCONV, nm,
                                "The static load of bearing '%s' did not settle at %g rad/s "
                                "within %zu iterations (last change %.3g of the largest load).",
                                nm, omega, max_iter, scale > 0 ? diff / scale : diff);
        }
        if (diff > prev_diff && relax > CORE_BEARING_LOAD_MIN_RELAX)
            relax *= 0.5;
        prev_diff = diff;
        for (size_t i = 0; i < 2 * nb; i++)
            ws->load[i] += relax * (ws->next[i] - ws->load[i]);
    }
    /* the converged loads (as solved at) join the history of ascending speeds */
    if (ws->n_hist > 0 && !(omega > ws->hist_w[ws->n_hist - 1]))
        ws->n_hist = 0;
    if (ws->n_hist == 2) {
        memcpy(ws->hist, ws->hist + 2 * nb, 2 * nb * sizeof *ws->hist);
        ws->hist_w[0] = ws->hist_w[1];
        ws->n_hist = 1;
    }
    for (size_t b = 0; b < nb; b++)
        if (core_bearing_load_from_static(u, b)) {
            ws->hist[2 * nb * ws->n_hist + 2 * b] = res[b].load[0];
            ws->hist[2 * nb * ws->n_hist + 2 * b + 1] = res[b].load[1];
        }
    ws->hist_w[ws->n_hist++] = omega;
    if (!added_mass)
        return CORE_OK;
    /* frequency-dependent coefficients at the converged loads (tilting pads) */
    for (size_t b = 0; b < nb && rc == CORE_OK; b++) {
        const core_bearing_geom *g = u->bearings[b].geometry;
        if (!g || g->kind != CORE_BEARING_KIND_TILT)
            continue;
        double L[2] = {res[b].load[0], res[b].load[1]};
        rc = solve_one(ws, ev[b], b, omega, L, 1, &res[b], clamped, err);
        if (rc != CORE_OK && bad)
            *bad = b;
    }
    return rc;
}
