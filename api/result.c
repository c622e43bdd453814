/* api/result.c — core results -> result JSON (see api/result.h).
 *
 * Shapes (SI values bare; rpm, Hz, degrees in the field names; node "index" is 0-based as in
 * requests, mode "index" counts from 1; z in m from the shaft top, downwards):
 *
 * modal:
 *   {"speed_rpm": s, "stable": bool, "solver": "dense" | "banded",
 *    "nodes": [{"index", "z"}],
 *    "modes": [{"index", "freq_hz", "freq_rpm", "natural_freq_hz", "damping_ratio",
 *               "log_decrement", "whirl", "whirl_ratio", "residual" (backward error
 *               |P(lambda) x| / ((|lambda|^2 |M| + |lambda| |D| + |K|) |x|), issue 12),
 *               "shape": [{"z", "x": {"re", "im"}, "y": {...}, "rx": {...}, "ry": {...},
 *                          "whirl_ratio"}],
 *               "supports": [{"bearing", "node", "z", "x": {...}, "y": {...}}]}],
 *                          (only with bearing supports: the support DOFs of the shape)
 *    "overdamped": [{"sigma", "natural_freq_hz", "damping_ratio"}]}
 *   sigma = Re(lambda) in 1/s; an overdamped root's damping_ratio is -sigma/|lambda| (1 for
 *   a root at lambda = 0, the limit along the negative real axis).
 *
 * campbell:
 *   {"speed_rpm": [...], "orders": [...], "solver": "dense" | "banded", "nodes": [...],
 *    "modes": [{"index", "freq_hz": [...], "freq_rpm": [...], "damping_ratio": [...],
 *               "whirl": [...], "residual": [...]}],
 *    "critical_speeds": [{"order", "mode", "whirl", "speed_rpm", "freq_hz", "damping_ratio",
 *                         "amplification_factor", "critically_damped"}]}
 *   one "modes" entry per tracked mode, arrays parallel to speed_rpm, null where the track
 *   has no mode at that speed; "mode" of a critical speed is the track's index; its
 *   damping_ratio is the mode's at the crossing, amplification_factor = 1 / (2 damping_ratio)
 *   (null when <= 1e-9), critically_damped = damping_ratio > 0.2 (AF < 2.5, API 684).
 *
 * unbalance_response (steady state, x(t) = A cos(Omega t + phi), phi in degrees, a lag is
 * negative; A in m for displacements, N for forces):
 *   {"speed_rpm": [...], "nodes": [...],
 *    "points": [{"name", "node", "z",
 *                "x": {"amplitude": [...], "phase_deg": [...]},
 *                "y": {"amplitude": [...], "phase_deg": [...]},
 *                "major": [...], "minor": [...],        orbit semi-axes, m
 *                "whirl": [...]}],                      "forward" | "backward" | "planar"
 *    "bearings": [{"name", "node", "z",
 *                  "fx": {"amplitude": [...], "phase_deg": [...]},
 *                  "fy": {"amplitude": [...], "phase_deg": [...]},
 *                  "max": [...]}]}                      peak force magnitude over a
 *                                                       revolution (force orbit major
 *                                                       semi-axis), N
 *   bearing forces are the force the shaft puts on the bearing, K_b u + C_b u' (docs/API.md), u
 *   relative to the bearing's support when it has one; arrays are parallel to speed_rpm.
 *   With bearing supports also
 *    "supports": [{"bearing", "node", "z", "x": {...}, "y": {...}, "major", "minor",
 *                  "fx": {...}, "fy": {...}, "max"}]     support displacement (m) and the
 *                                                       force it puts on ground, K_s u_s +
 *                                                       C_s u_s' (N)
 *
 * static (stationary point under the magnetic pull and the constant loads, MODEL §5):
 *   {"speed_rpm": s, "found": bool, "stable": bool, "load_factor": lambda,
 *    "stator_contact": bool,      no stationary point (the rotor is pulled onto the stator)
 *                                 or an air-gap eccentricity >= 1 at a rim end
 *    "eccentricity": {"hub", "rim_top", "rim_bottom"},        |q + u_ie| / dR (air gap)
 *    "rotor_displacement": {"hub", "rim_top", "rim_bottom"},  |q| / dR (paper D's e')
 *    "magnetic_force": {"fx", "fy" (N), "mx", "my" (N m)},
 *    "max_real": largest Re(lambda) of the linearization, 1/s (< 0: stable),
 *    "continuation": {"steps", "rejected", "iterations"},
 *    "generator": {"node", "hub_z", "rim_height", "rim_offset", "air_gap",
 *                  "stator_eccentricity": {"x", "y"}},              when the unit has one
 *    "turbine": {"node", "z", "displacement", "clearance", "contact"}, when the unit has one
 *    "nodes": [{"index", "z", "x", "y", "rx", "ry"}],                 m and rad
 *    "bearing_loads": [{"name", "node", "z", "fx", "fy", "magnitude", "direction_deg"}],
 *    "supports": [{"bearing", "node", "z", "x", "y", "fx", "fy", "magnitude",
 *                  "direction_deg"}],   with bearing supports: displacement (m), K_s u_s (N)
 *    "modes": [...], "overdamped": [...]}                             as in modal
 *   eccentricities are fractions of the air gap (0 without a generator); "rim_top" is the
 *   rim's upper end xi = l - h/2, "rim_bottom" xi = l + h/2; bearing loads are the force the
 *   shaft puts on the bearing, K_b u (u relative to its support when it has one);
 *   direction_deg = atan2(fy, fx). With found = false every
 *   value is that of the last load factor reached (the state at the fold). */
#include "api/result.h"

#include <cjson/cJSON.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/json_build.h"
#include "api/units.h"
#include "core/mem.h"

void api_component_name(char *out, size_t n, const char *name, const char *kind, size_t index)
{
    if (name && name[0])
        snprintf(out, n, "%s", name);
    else
        snprintf(out, n, "%s %zu", kind, index + 1);
}

static void push_num(api_jb *b, cJSON *a, double v, const char *key)
{
    if (b->rc || !a || !api_jb_finite_ok(b, v, key))
        return;
    api_jb_push(b, a, cJSON_CreateNumber(v));
}

static void push_null(api_jb *b, cJSON *a)
{
    if (b->rc || !a)
        return;
    api_jb_push(b, a, cJSON_CreateNull());
}

static void push_str(api_jb *b, cJSON *a, const char *s)
{
    if (b->rc || !a)
        return;
    api_jb_push(b, a, cJSON_CreateString(s));
}

static void cplx(api_jb *b, cJSON *obj, const char *key, double complex v)
{
    cJSON *o = api_jb_sub(b, obj, key);
    api_jb_num(b, o, "re", creal(v));
    api_jb_num(b, o, "im", cimag(v));
}

static void nodes(api_jb *b, cJSON *root, const core_model *model)
{
    cJSON *a = api_jb_arr(b, root, "nodes");
    size_t n = core_model_n_nodes(model);
    for (size_t i = 0; i < n && !b->rc; i++) {
        cJSON *o = api_jb_push_obj(b, a);
        api_jb_num(b, o, "index", (double)i);
        api_jb_num(b, o, "z", core_model_node_z(model, i));
    }
}

/* ---- modal ------------------------------------------------------------------------------ */

/* "supports": [{"bearing", "node", "z", "x", "y"}] of one mode shape (bearing-support DOFs),
 * only when the model has supports. */
static void
supports_shape(api_jb *bp, cJSON *o, const double complex *shape, const core_model *model)
{
    if (core_model_n_supports(model) == 0)
        return;
    const core_unit *unit = core_model_unit(model);
    cJSON *a = api_jb_arr(bp, o, "supports");
    for (size_t j = 0; j < unit->n_bearings && !bp->rc; j++) {
        size_t ds = core_model_support_dof(model, j);
        if (ds == (size_t)-1)
            continue;
        char name[64];
        api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
        size_t node = core_model_bearing_node(model, j);
        cJSON *e = api_jb_push_obj(bp, a);
        api_jb_str(bp, e, "bearing", name);
        api_jb_num(bp, e, "node", (double)node);
        api_jb_num(bp, e, "z", core_model_node_z(model, node));
        cplx(bp, e, "x", shape[ds]);
        cplx(bp, e, "y", shape[ds + 1]);
    }
}

/* "modes" and "overdamped" of one eigen-analysis (docs/API.md modal shapes) into root. */
static void modes_json(api_jb *bp, cJSON *root, const core_modes *modes, const core_model *model)
{
    size_t n_nodes = core_model_n_nodes(model);
    cJSON *ma = api_jb_arr(bp, root, "modes");
    for (size_t m = 0; m < modes->n_modes && !bp->rc; m++) {
        const core_mode *md = &modes->modes[m];
        snprintf(bp->ctx, sizeof bp->ctx, "mode %zu", m + 1);
        cJSON *o = api_jb_push_obj(bp, ma);
        double f = api_rad_s_to_hz(md->wd);
        api_jb_num(bp, o, "index", (double)(m + 1));
        api_jb_num(bp, o, "freq_hz", f);
        api_jb_num(bp, o, "freq_rpm", api_hz_to_rpm(f));
        api_jb_num(bp, o, "natural_freq_hz", api_rad_s_to_hz(md->wn));
        api_jb_num(bp, o, "damping_ratio", md->zeta);
        api_jb_num(bp, o, "log_decrement", md->logdec);
        api_jb_str(bp, o, "whirl", core_whirl_name(md->whirl));
        api_jb_num(bp, o, "whirl_ratio", md->whirl_ratio);
        api_jb_num(bp, o, "residual", md->residual);
        cJSON *sa = api_jb_arr(bp, o, "shape");
        for (size_t i = 0; i < n_nodes && !bp->rc; i++) {
            cJSON *e = api_jb_push_obj(bp, sa);
            api_jb_num(bp, e, "z", core_model_node_z(model, i));
            cplx(bp, e, "x", md->shape[core_dof(i, CORE_DOF_X)]);
            cplx(bp, e, "y", md->shape[core_dof(i, CORE_DOF_Y)]);
            cplx(bp, e, "rx", md->shape[core_dof(i, CORE_DOF_RX)]);
            cplx(bp, e, "ry", md->shape[core_dof(i, CORE_DOF_RY)]);
            api_jb_num(bp, e, "whirl_ratio", md->node_whirl_ratio[i]);
        }
        supports_shape(bp, o, md->shape, model);
    }
    cJSON *oa = api_jb_arr(bp, root, "overdamped");
    for (size_t j = 0; j < modes->n_overdamped && !bp->rc; j++) {
        double complex l = modes->overdamped[j];
        double mag = cabs(l);
        snprintf(bp->ctx, sizeof bp->ctx, "overdamped root %zu", j + 1);
        cJSON *o = api_jb_push_obj(bp, oa);
        api_jb_num(bp, o, "sigma", creal(l));
        api_jb_num(bp, o, "natural_freq_hz", api_rad_s_to_hz(mag));
        api_jb_num(bp, o, "damping_ratio", mag > 0 ? -creal(l) / mag : 1.0);
    }
}

core_code api_result_modal_tree(
    const core_modes *modes, const core_model *model, double speed_rpm, cJSON **out, core_err *err)
{
    api_jb b = {CORE_OK, err, ""};
    *out = NULL;
    size_t n_nodes = core_model_n_nodes(model);
    if (modes->n_nodes != n_nodes)
        return core_err_set(err, CORE_E_INTERNAL, "result",
                            "the modes do not belong to this model (%zu vs %zu nodes)",
                            modes->n_nodes, n_nodes);
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the analysis");
    api_jb_num(&b, root, "speed_rpm", speed_rpm);
    api_jb_bool(&b, root, "stable", modes->stable);
    api_jb_str(&b, root, "solver", core_eig_solver_name(modes->solver));
    nodes(&b, root, model);
    modes_json(&b, root, modes, model);
    return api_jb_take(&b, root, out);
}

/* ---- campbell --------------------------------------------------------------------------- */

core_code api_result_campbell_tree(const core_campbell *cb,
                                   const core_model *model,
                                   const double *speeds_rpm,
                                   size_t n_orders,
                                   const double *orders,
                                   cJSON **out,
                                   core_err *err)
{
    api_jb b = {CORE_OK, err, ""};
    *out = NULL;
    size_t ns = core_campbell_n_speeds(cb), nt = core_campbell_n_tracks(cb);
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the sweep");
    cJSON *sa = api_jb_arr(&b, root, "speed_rpm");
    for (size_t i = 0; i < ns; i++)
        push_num(&b, sa, speeds_rpm[i], "speed_rpm");
    cJSON *oa = api_jb_arr(&b, root, "orders");
    for (size_t i = 0; i < n_orders; i++)
        push_num(&b, oa, orders[i], "order");
    /* banded only when every speed ran banded (AUTO may fall back to dense, core/eig.h) */
    core_eig_solver solver = CORE_EIG_BANDED;
    for (size_t i = 0; i < ns; i++)
        if (core_campbell_modes_at(cb, i)->solver != CORE_EIG_BANDED)
            solver = CORE_EIG_DENSE;
    api_jb_str(&b, root, "solver", core_eig_solver_name(solver));
    nodes(&b, root, model);
    cJSON *ma = api_jb_arr(&b, root, "modes");
    for (size_t t = 0; t < nt && !b.rc; t++) {
        snprintf(b.ctx, sizeof b.ctx, "tracked mode %zu", t + 1);
        cJSON *o = api_jb_push_obj(&b, ma);
        api_jb_num(&b, o, "index", (double)(t + 1));
        cJSON *fh = api_jb_arr(&b, o, "freq_hz"), *fr = api_jb_arr(&b, o, "freq_rpm");
        cJSON *za = api_jb_arr(&b, o, "damping_ratio"), *wa = api_jb_arr(&b, o, "whirl");
        cJSON *ra = api_jb_arr(&b, o, "residual");
        for (size_t i = 0; i < ns && !b.rc; i++) {
            double wd = core_campbell_wd(cb, t, i);
            if (isnan(wd)) { /* no mode on this track here: the documented null */
                push_null(&b, fh);
                push_null(&b, fr);
                push_null(&b, za);
                push_null(&b, wa);
                push_null(&b, ra);
                continue;
            }
            push_num(
                &b, ra,
                core_campbell_modes_at(cb, i)->modes[core_campbell_track_mode(cb, t, i)].residual,
                "residual");
            double f = api_rad_s_to_hz(wd);
            push_num(&b, fh, f, "freq_hz");
            push_num(&b, fr, api_hz_to_rpm(f), "freq_rpm");
            push_num(&b, za, core_campbell_zeta(cb, t, i), "damping_ratio");
            push_str(&b, wa, core_whirl_name(core_campbell_whirl(cb, t, i)));
        }
    }
    cJSON *ca = api_jb_arr(&b, root, "critical_speeds");
    size_t nc = core_campbell_n_critical(cb);
    for (size_t i = 0; i < nc && !b.rc; i++) {
        const core_critical_speed *c = core_campbell_critical(cb, i);
        snprintf(b.ctx, sizeof b.ctx, "critical speed %zu", i + 1);
        cJSON *o = api_jb_push_obj(&b, ca);
        api_jb_num(&b, o, "order", c->order);
        api_jb_num(&b, o, "mode", (double)(c->track + 1));
        api_jb_str(&b, o, "whirl", core_whirl_name(c->whirl));
        api_jb_num(&b, o, "speed_rpm", api_rad_s_to_rpm(c->omega));
        api_jb_num(&b, o, "freq_hz", api_rad_s_to_hz(c->wd));
        api_jb_num(&b, o, "damping_ratio", c->zeta);
        /* API 684's amplification factor by the half-power rule, AF = 1 / (2 zeta); an
         * unstable or undamped mode (zeta <= 1e-9, the eigen-solver's rounding level) has
         * none (null). AF < 2.5 (zeta > 0.2) is "critically damped" in API 617/684: no
         * separation margin is required from such a crossing. */
        if (c->zeta > 1e-9)
            api_jb_num(&b, o, "amplification_factor", 0.5 / c->zeta);
        else
            api_jb_null(&b, o, "amplification_factor");
        api_jb_bool(&b, o, "critically_damped", c->zeta > API_CRITICALLY_DAMPED_ZETA);
    }
    return api_jb_take(&b, root, out);
}

/* ---- unbalance response ----------------------------------------------------------------- */

/* {"amplitude": [...], "phase_deg": [...]} of a complex amplitude over the speeds. */
typedef struct harm {
    cJSON *amp, *phase;
} harm;

static harm harmonic(api_jb *b, cJSON *obj, const char *key)
{
    cJSON *o = api_jb_sub(b, obj, key);
    harm h = {api_jb_arr(b, o, "amplitude"), api_jb_arr(b, o, "phase_deg")};
    return h;
}

/* x(t) = Re(X e^{i w t}) = |X| cos(w t + arg X): the phase is arg X (docs/API.md sign). */
static void harm_push(api_jb *b, harm h, double complex v)
{
    push_num(b, h.amp, cabs(v), "amplitude");
    push_num(b, h.phase, api_rad_to_deg(carg(v)), "phase_deg");
}

static const char *orbit_whirl(int dir)
{
    return dir > 0 ? "forward" : dir < 0 ? "backward" : "planar";
}

/* "supports": per bearing support its displacement (x, y harmonics, orbit major / minor) and
 * the force it puts on ground, K_s u_s + C_s u_s' (fx, fy harmonics, max = force orbit major
 * semi-axis); only when the model has supports. */
static void
unbalance_supports(api_jb *bp, cJSON *root, const core_unbalance *ub, const core_model *model)
{
    if (core_model_n_supports(model) == 0)
        return;
    const core_unit *unit = core_model_unit(model);
    size_t ns = core_unbalance_n_speeds(ub);
    cJSON *sa = api_jb_arr(bp, root, "supports");
    for (size_t j = 0; j < unit->n_bearings && !bp->rc; j++) {
        size_t ds = core_model_support_dof(model, j);
        if (ds == (size_t)-1)
            continue;
        char name[64];
        api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
        snprintf(bp->ctx, sizeof bp->ctx, "support of bearing '%.40s'", name);
        size_t node = core_model_bearing_node(model, j);
        cJSON *o = api_jb_push_obj(bp, sa);
        api_jb_str(bp, o, "bearing", name);
        api_jb_num(bp, o, "node", (double)node);
        api_jb_num(bp, o, "z", core_model_node_z(model, node));
        harm hx = harmonic(bp, o, "x"), hy = harmonic(bp, o, "y");
        cJSON *maj = api_jb_arr(bp, o, "major"), *min = api_jb_arr(bp, o, "minor");
        harm fx = harmonic(bp, o, "fx"), fy = harmonic(bp, o, "fy");
        cJSON *mx = api_jb_arr(bp, o, "max");
        for (size_t i = 0; i < ns && !bp->rc; i++) {
            double complex X = core_unbalance_q(ub, i, ds), Y = core_unbalance_q(ub, i, ds + 1);
            double complex FX = 0, FY = 0;
            core_unbalance_support_force(ub, i, j, &FX, &FY);
            double a = 0, c = 0, fa = 0, fc = 0;
            int dir = 0;
            core_orbit_axes(X, Y, &a, &c, &dir);
            core_orbit_axes(FX, FY, &fa, &fc, &dir);
            harm_push(bp, hx, X);
            harm_push(bp, hy, Y);
            push_num(bp, maj, a, "major");
            push_num(bp, min, c, "minor");
            harm_push(bp, fx, FX);
            harm_push(bp, fy, FY);
            push_num(bp, mx, fa, "max");
        }
    }
}

core_code api_result_unbalance_tree(const core_unbalance *ub,
                                    const core_model *model,
                                    const double *speeds_rpm,
                                    size_t n_points,
                                    const api_result_point *points,
                                    cJSON **out,
                                    core_err *err)
{
    api_jb b = {CORE_OK, err, ""};
    *out = NULL;
    size_t ns = core_unbalance_n_speeds(ub), n_nodes = core_model_n_nodes(model);
    for (size_t p = 0; p < n_points; p++)
        if (points[p].node >= n_nodes)
            return core_err_set(err, CORE_E_INVALID, "result",
                                "point '%.60s' names node %zu; the model has %zu nodes",
                                points[p].name, points[p].node, n_nodes);
    const core_unit *unit = core_model_unit(model);
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the sweep");
    cJSON *sa = api_jb_arr(&b, root, "speed_rpm");
    for (size_t i = 0; i < ns; i++)
        push_num(&b, sa, speeds_rpm[i], "speed_rpm");
    nodes(&b, root, model);

    cJSON *pa = api_jb_arr(&b, root, "points");
    for (size_t p = 0; p < n_points && !b.rc; p++) {
        size_t node = points[p].node;
        snprintf(b.ctx, sizeof b.ctx, "point '%.40s'", points[p].name);
        cJSON *o = api_jb_push_obj(&b, pa);
        api_jb_str(&b, o, "name", points[p].name);
        api_jb_num(&b, o, "node", (double)node);
        api_jb_num(&b, o, "z", core_model_node_z(model, node));
        harm hx = harmonic(&b, o, "x"), hy = harmonic(&b, o, "y");
        cJSON *maj = api_jb_arr(&b, o, "major"), *min = api_jb_arr(&b, o, "minor"),
              *wh = api_jb_arr(&b, o, "whirl");
        for (size_t i = 0; i < ns && !b.rc; i++) {
            double complex X = core_unbalance_q(ub, i, core_dof(node, CORE_DOF_X));
            double complex Y = core_unbalance_q(ub, i, core_dof(node, CORE_DOF_Y));
            double a = 0, c = 0;
            int dir = 0;
            core_orbit_axes(X, Y, &a, &c, &dir);
            harm_push(&b, hx, X);
            harm_push(&b, hy, Y);
            push_num(&b, maj, a, "major");
            push_num(&b, min, c, "minor");
            push_str(&b, wh, orbit_whirl(dir));
        }
    }

    cJSON *ba = api_jb_arr(&b, root, "bearings");
    for (size_t j = 0; j < unit->n_bearings && !b.rc; j++) {
        char name[64];
        api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
        snprintf(b.ctx, sizeof b.ctx, "bearing '%.40s'", name);
        size_t node = core_model_bearing_node(model, j);
        cJSON *o = api_jb_push_obj(&b, ba);
        api_jb_str(&b, o, "name", name);
        api_jb_num(&b, o, "node", (double)node);
        api_jb_num(&b, o, "z", core_model_node_z(model, node));
        harm hx = harmonic(&b, o, "fx"), hy = harmonic(&b, o, "fy");
        cJSON *mx = api_jb_arr(&b, o, "max");
        for (size_t i = 0; i < ns && !b.rc; i++) {
            double complex fx = 0, fy = 0;
            core_unbalance_bearing_force(ub, i, j, &fx, &fy);
            double a = 0, c = 0;
            int dir = 0;
            core_orbit_axes(fx, fy, &a, &c, &dir);
            harm_push(&b, hx, fx);
            harm_push(&b, hy, fy);
            push_num(&b, mx, a, "max");
        }
    }
    unbalance_supports(&b, root, ub, model);
    return api_jb_take(&b, root, out);
}

/* ---- static ----------------------------------------------------------------------------- */

static void rim_triple(api_jb *b, cJSON *root, const char *key, double hub, double top, double bot)
{
    cJSON *o = api_jb_sub(b, root, key);
    api_jb_num(b, o, "hub", hub);
    api_jb_num(b, o, "rim_top", top);
    api_jb_num(b, o, "rim_bottom", bot);
}

core_code api_result_static_tree(const core_static_result *r,
                                 const core_model *model,
                                 double speed_rpm,
                                 cJSON **out,
                                 core_err *err)
{
    api_jb b = {CORE_OK, err, ""};
    *out = NULL;
    size_t n_nodes = core_model_n_nodes(model);
    const core_unit *unit = core_model_unit(model);
    if (r->n_dof != core_model_n_dof(model) || r->n_bearings != unit->n_bearings ||
        r->modes->n_nodes != n_nodes)
        return core_err_set(err, CORE_E_INTERNAL, "result",
                            "the static result does not belong to this model");
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the stationary point");
    api_jb_num(&b, root, "speed_rpm", speed_rpm);
    api_jb_bool(&b, root, "found", r->found);
    api_jb_bool(&b, root, "stable", r->stable);
    api_jb_num(&b, root, "load_factor", r->load_factor);
    int touch = !r->found || fmax(r->ecc_rim_top, r->ecc_rim_bottom) >= 1.0 || r->ecc_hub >= 1.0;
    api_jb_bool(&b, root, "stator_contact", unit->has_generator && touch);
    rim_triple(&b, root, "eccentricity", r->ecc_hub, r->ecc_rim_top, r->ecc_rim_bottom);
    rim_triple(&b, root, "rotor_displacement", r->disp_hub, r->disp_rim_top, r->disp_rim_bottom);
    cJSON *mf = api_jb_sub(&b, root, "magnetic_force");
    api_jb_num(&b, mf, "fx", r->magnetic[0]);
    api_jb_num(&b, mf, "fy", r->magnetic[1]);
    api_jb_num(&b, mf, "mx", r->magnetic[2]);
    api_jb_num(&b, mf, "my", r->magnetic[3]);
    api_jb_num(&b, root, "max_real", r->modes->max_real);
    cJSON *ct = api_jb_sub(&b, root, "continuation");
    api_jb_num(&b, ct, "steps", (double)r->steps);
    api_jb_num(&b, ct, "rejected", (double)r->rejected);
    api_jb_num(&b, ct, "iterations", (double)r->iterations);
    if (unit->has_generator) {
        const core_generator *g = &unit->generator;
        cJSON *go = api_jb_sub(&b, root, "generator");
        api_jb_num(&b, go, "node", (double)core_model_generator_node(model));
        api_jb_num(&b, go, "hub_z", core_model_node_z(model, core_model_generator_node(model)));
        api_jb_num(&b, go, "rim_height", g->rim_height);
        api_jb_num(&b, go, "rim_offset", g->rim_offset);
        api_jb_num(&b, go, "air_gap", g->air_gap);
        cJSON *se = api_jb_sub(&b, go, "stator_eccentricity");
        api_jb_num(&b, se, "x", g->stator_ecc_x);
        api_jb_num(&b, se, "y", g->stator_ecc_y);
    }
    if (unit->has_turbine) {
        size_t tn = core_model_turbine_node(model);
        cJSON *to = api_jb_sub(&b, root, "turbine");
        api_jb_num(&b, to, "node", (double)tn);
        api_jb_num(&b, to, "z", core_model_node_z(model, tn));
        api_jb_num(&b, to, "displacement", r->turbine_radius);
        api_jb_num(&b, to, "clearance", unit->turbine.clearance);
        api_jb_bool(&b, to, "contact", r->turbine_contact);
    }
    cJSON *na = api_jb_arr(&b, root, "nodes");
    for (size_t i = 0; i < n_nodes && !b.rc; i++) {
        snprintf(b.ctx, sizeof b.ctx, "node %zu", i);
        cJSON *o = api_jb_push_obj(&b, na);
        api_jb_num(&b, o, "index", (double)i);
        api_jb_num(&b, o, "z", core_model_node_z(model, i));
        api_jb_num(&b, o, "x", r->q[core_dof(i, CORE_DOF_X)]);
        api_jb_num(&b, o, "y", r->q[core_dof(i, CORE_DOF_Y)]);
        api_jb_num(&b, o, "rx", r->q[core_dof(i, CORE_DOF_RX)]);
        api_jb_num(&b, o, "ry", r->q[core_dof(i, CORE_DOF_RY)]);
    }
    cJSON *ba = api_jb_arr(&b, root, "bearing_loads");
    for (size_t j = 0; j < unit->n_bearings && !b.rc; j++) {
        char name[64];
        api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
        snprintf(b.ctx, sizeof b.ctx, "bearing '%.40s'", name);
        size_t node = core_model_bearing_node(model, j);
        double fx = r->bearing_load[2 * j], fy = r->bearing_load[2 * j + 1];
        cJSON *o = api_jb_push_obj(&b, ba);
        api_jb_str(&b, o, "name", name);
        api_jb_num(&b, o, "node", (double)node);
        api_jb_num(&b, o, "z", core_model_node_z(model, node));
        api_jb_num(&b, o, "fx", fx);
        api_jb_num(&b, o, "fy", fy);
        api_jb_num(&b, o, "magnitude", hypot(fx, fy));
        api_jb_num(&b, o, "direction_deg", api_rad_to_deg(atan2(fy, fx)));
    }
    if (core_model_n_supports(model) > 0) {
        cJSON *sa = api_jb_arr(&b, root, "supports");
        for (size_t j = 0; j < unit->n_bearings && !b.rc; j++) {
            if (core_model_support_dof(model, j) == (size_t)-1)
                continue;
            char name[64];
            api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
            snprintf(b.ctx, sizeof b.ctx, "support of bearing '%.40s'", name);
            size_t node = core_model_bearing_node(model, j);
            double fx = r->support_load[2 * j], fy = r->support_load[2 * j + 1];
            cJSON *o = api_jb_push_obj(&b, sa);
            api_jb_str(&b, o, "bearing", name);
            api_jb_num(&b, o, "node", (double)node);
            api_jb_num(&b, o, "z", core_model_node_z(model, node));
            api_jb_num(&b, o, "x", r->support_q[2 * j]);
            api_jb_num(&b, o, "y", r->support_q[2 * j + 1]);
            api_jb_num(&b, o, "fx", fx);
            api_jb_num(&b, o, "fy", fy);
            api_jb_num(&b, o, "magnitude", hypot(fx, fy));
            api_jb_num(&b, o, "direction_deg", api_rad_to_deg(atan2(fy, fx)));
        }
    }
    modes_json(&b, root, r->modes, model);
    return api_jb_take(&b, root, out);
}

/* ---- the same as text (for callers outside the generic job) ---------------------------- */

core_code api_result_modal(
    const core_modes *modes, const core_model *model, double speed_rpm, char **json, core_err *err)
{
    cJSON *t = NULL;
    *json = NULL;
    core_code rc = api_result_modal_tree(modes, model, speed_rpm, &t, err);
    return rc == CORE_OK ? api_json_print_take(t, json, "result", err) : rc;
}

core_code api_result_unbalance(const core_unbalance *ub,
                               const core_model *model,
                               const double *speeds_rpm,
                               size_t n_points,
                               const api_result_point *points,
                               char **json,
                               core_err *err)
{
    cJSON *t = NULL;
    *json = NULL;
    core_code rc = api_result_unbalance_tree(ub, model, speeds_rpm, n_points, points, &t, err);
    return rc == CORE_OK ? api_json_print_take(t, json, "result", err) : rc;
}
