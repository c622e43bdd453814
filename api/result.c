/* api/result.c — core results -> result JSON (see api/result.h).
 *
 * Shapes (SI values bare; rpm, Hz, degrees in the field names; node "index" is 0-based as in
 * requests, mode "index" counts from 1; z in m from the shaft top, downwards):
 *
 * modal:
 *   {"speed_rpm": s, "stable": bool,
 *    "nodes": [{"index", "z"}],
 *    "modes": [{"index", "freq_hz", "freq_rpm", "natural_freq_hz", "damping_ratio",
 *               "log_decrement", "whirl", "whirl_ratio",
 *               "shape": [{"z", "x": {"re", "im"}, "y": {...}, "rx": {...}, "ry": {...},
 *                          "whirl_ratio"}]}],
 *    "overdamped": [{"sigma", "natural_freq_hz", "damping_ratio"}]}
 *   sigma = Re(lambda) in 1/s; an overdamped root's damping_ratio is -sigma/|lambda| (1 for
 *   a root at lambda = 0, the limit along the negative real axis).
 *
 * campbell:
 *   {"speed_rpm": [...], "orders": [...], "nodes": [...],
 *    "modes": [{"index", "freq_hz": [...], "freq_rpm": [...], "damping_ratio": [...],
 *               "whirl": [...]}],
 *    "critical_speeds": [{"order", "mode", "whirl", "speed_rpm", "freq_hz"}]}
 *   one "modes" entry per tracked mode, arrays parallel to speed_rpm, null where the track
 *   has no mode at that speed; "mode" of a critical speed is the track's index.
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
 *   bearing forces are the force the shaft puts on the bearing, K_b u + C_b u' (API.md);
 *   arrays are parallel to speed_rpm.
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
 *    "modes": [...], "overdamped": [...]}                             as in modal
 *   eccentricities are fractions of the air gap (0 without a generator); "rim_top" is the
 *   rim's upper end xi = l - h/2, "rim_bottom" xi = l + h/2; bearing loads are the force the
 *   shaft puts on the bearing, K_b u; direction_deg = atan2(fy, fx). With found = false every
 *   value is that of the last load factor reached (the state at the fold). */
#include "api/result.h"

#include <cjson/cJSON.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/units.h"
#include "core/mem.h"

void api_component_name(char *out, size_t n, const char *name, const char *kind, size_t index)
{
    if (name && name[0])
        snprintf(out, n, "%s", name);
    else
        snprintf(out, n, "%s %zu", kind, index + 1);
}

/* ---- a cJSON builder with one sticky error ---------------------------------------------- */

typedef struct jb {
    core_code rc;
    core_err *err;
    char ctx[64]; /* what is being written, for the error sentence ("mode 3") */
} jb;

static void nomem(jb *b)
{
    if (b->rc == CORE_OK)
        b->rc = core_err_set(b->err, CORE_E_NOMEM, "result", "out of memory writing the result");
}

static int finite_ok(jb *b, double v, const char *key)
{
    if (isfinite(v))
        return 1;
    if (b->rc == CORE_OK)
        b->rc = core_err_set(b->err, CORE_E_NONFINITE, "result",
                             "the computed %s of %s is not a finite number", key,
                             b->ctx[0] ? b->ctx : "the result");
    return 0;
}

static void num(jb *b, cJSON *obj, const char *key, double v)
{
    if (b->rc || !obj || !finite_ok(b, v, key))
        return;
    if (!cJSON_AddNumberToObject(obj, key, v))
        nomem(b);
}

static void str(jb *b, cJSON *obj, const char *key, const char *s)
{
    if (b->rc || !obj)
        return;
    if (!cJSON_AddStringToObject(obj, key, s))
        nomem(b);
}

static void boolean(jb *b, cJSON *obj, const char *key, int v)
{
    if (b->rc || !obj)
        return;
    if (!cJSON_AddBoolToObject(obj, key, v ? 1 : 0))
        nomem(b);
}

static cJSON *arr(jb *b, cJSON *obj, const char *key)
{
    if (b->rc || !obj)
        return NULL;
    cJSON *a = cJSON_AddArrayToObject(obj, key);
    if (!a)
        nomem(b);
    return a;
}

static cJSON *sub(jb *b, cJSON *obj, const char *key)
{
    if (b->rc || !obj)
        return NULL;
    cJSON *o = cJSON_AddObjectToObject(obj, key);
    if (!o)
        nomem(b);
    return o;
}

/* Append item to array a; item is consumed on every path (STYLE O2 — cJSON_AddItemToArray
 * alone takes ownership only on success). */
static cJSON *push(jb *b, cJSON *a, cJSON *item)
{
    if (b->rc || !a || !item) {
        cJSON_Delete(item);
        if (!item)
            nomem(b);
        return NULL;
    }
    if (!cJSON_AddItemToArray(a, item)) {
        cJSON_Delete(item);
        nomem(b);
        return NULL;
    }
    return item;
}

static cJSON *push_obj(jb *b, cJSON *a)
{
    if (b->rc || !a)
        return NULL;
    return push(b, a, cJSON_CreateObject());
}

static void push_num(jb *b, cJSON *a, double v, const char *key)
{
    if (b->rc || !a || !finite_ok(b, v, key))
        return;
    push(b, a, cJSON_CreateNumber(v));
}

static void push_null(jb *b, cJSON *a)
{
    if (b->rc || !a)
        return;
    push(b, a, cJSON_CreateNull());
}

static void push_str(jb *b, cJSON *a, const char *s)
{
    if (b->rc || !a)
        return;
    push(b, a, cJSON_CreateString(s));
}

static void cplx(jb *b, cJSON *obj, const char *key, double complex v)
{
    cJSON *o = sub(b, obj, key);
    num(b, o, "re", creal(v));
    num(b, o, "im", cimag(v));
}

static void nodes(jb *b, cJSON *root, const core_model *model)
{
    cJSON *a = arr(b, root, "nodes");
    size_t n = core_model_n_nodes(model);
    for (size_t i = 0; i < n && !b->rc; i++) {
        cJSON *o = push_obj(b, a);
        num(b, o, "index", (double)i);
        num(b, o, "z", core_model_node_z(model, i));
    }
}

/* Print root unformatted into core_malloc memory (api_free frees it) and delete root. */
static core_code finish(jb *b, cJSON *root, char **json)
{
    *json = NULL;
    if (b->rc == CORE_OK && !root)
        nomem(b);
    if (b->rc == CORE_OK) {
        char *text = cJSON_PrintUnformatted(root);
        if (!text) {
            nomem(b);
        } else {
            size_t n = strlen(text);
            char *copy = core_malloc(n + 1);
            if (!copy)
                nomem(b);
            else
                memcpy(copy, text, n + 1);
            cJSON_free(text);
            *json = copy;
        }
    }
    cJSON_Delete(root);
    return b->rc;
}

/* ---- modal ------------------------------------------------------------------------------ */

/* "modes" and "overdamped" of one eigen-analysis (API.md modal shapes) into root. */
static void modes_json(jb *bp, cJSON *root, const core_modes *modes, const core_model *model)
{
    size_t n_nodes = core_model_n_nodes(model);
    cJSON *ma = arr(bp, root, "modes");
    for (size_t m = 0; m < modes->n_modes && !bp->rc; m++) {
        const core_mode *md = &modes->modes[m];
        snprintf(bp->ctx, sizeof bp->ctx, "mode %zu", m + 1);
        cJSON *o = push_obj(bp, ma);
        double f = api_rad_s_to_hz(md->wd);
        num(bp, o, "index", (double)(m + 1));
        num(bp, o, "freq_hz", f);
        num(bp, o, "freq_rpm", api_hz_to_rpm(f));
        num(bp, o, "natural_freq_hz", api_rad_s_to_hz(md->wn));
        num(bp, o, "damping_ratio", md->zeta);
        num(bp, o, "log_decrement", md->logdec);
        str(bp, o, "whirl", core_whirl_name(md->whirl));
        num(bp, o, "whirl_ratio", md->whirl_ratio);
        cJSON *sa = arr(bp, o, "shape");
        for (size_t i = 0; i < n_nodes && !bp->rc; i++) {
            cJSON *e = push_obj(bp, sa);
            num(bp, e, "z", core_model_node_z(model, i));
            cplx(bp, e, "x", md->shape[core_dof(i, CORE_DOF_X)]);
            cplx(bp, e, "y", md->shape[core_dof(i, CORE_DOF_Y)]);
            cplx(bp, e, "rx", md->shape[core_dof(i, CORE_DOF_RX)]);
            cplx(bp, e, "ry", md->shape[core_dof(i, CORE_DOF_RY)]);
            num(bp, e, "whirl_ratio", md->node_whirl_ratio[i]);
        }
    }
    cJSON *oa = arr(bp, root, "overdamped");
    for (size_t j = 0; j < modes->n_overdamped && !bp->rc; j++) {
        double complex l = modes->overdamped[j];
        double mag = cabs(l);
        snprintf(bp->ctx, sizeof bp->ctx, "overdamped root %zu", j + 1);
        cJSON *o = push_obj(bp, oa);
        num(bp, o, "sigma", creal(l));
        num(bp, o, "natural_freq_hz", api_rad_s_to_hz(mag));
        num(bp, o, "damping_ratio", mag > 0 ? -creal(l) / mag : 1.0);
    }
}

core_code api_result_modal(
    const core_modes *modes, const core_model *model, double speed_rpm, char **json, core_err *err)
{
    jb b = {CORE_OK, err, ""};
    *json = NULL;
    size_t n_nodes = core_model_n_nodes(model);
    if (modes->n_nodes != n_nodes)
        return core_err_set(err, CORE_E_INTERNAL, "result",
                            "the modes do not belong to this model (%zu vs %zu nodes)",
                            modes->n_nodes, n_nodes);
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the analysis");
    num(&b, root, "speed_rpm", speed_rpm);
    boolean(&b, root, "stable", modes->stable);
    nodes(&b, root, model);
    modes_json(&b, root, modes, model);
    return finish(&b, root, json);
}

/* ---- campbell --------------------------------------------------------------------------- */

core_code api_result_campbell(const core_campbell *cb,
                              const core_model *model,
                              const double *speeds_rpm,
                              size_t n_orders,
                              const double *orders,
                              char **json,
                              core_err *err)
{
    jb b = {CORE_OK, err, ""};
    *json = NULL;
    size_t ns = core_campbell_n_speeds(cb), nt = core_campbell_n_tracks(cb);
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the sweep");
    cJSON *sa = arr(&b, root, "speed_rpm");
    for (size_t i = 0; i < ns; i++)
        push_num(&b, sa, speeds_rpm[i], "speed_rpm");
    cJSON *oa = arr(&b, root, "orders");
    for (size_t i = 0; i < n_orders; i++)
        push_num(&b, oa, orders[i], "order");
    nodes(&b, root, model);
    cJSON *ma = arr(&b, root, "modes");
    for (size_t t = 0; t < nt && !b.rc; t++) {
        snprintf(b.ctx, sizeof b.ctx, "tracked mode %zu", t + 1);
        cJSON *o = push_obj(&b, ma);
        num(&b, o, "index", (double)(t + 1));
        cJSON *fh = arr(&b, o, "freq_hz"), *fr = arr(&b, o, "freq_rpm");
        cJSON *za = arr(&b, o, "damping_ratio"), *wa = arr(&b, o, "whirl");
        for (size_t i = 0; i < ns && !b.rc; i++) {
            double wd = core_campbell_wd(cb, t, i);
            if (isnan(wd)) { /* no mode on this track here: the documented null */
                push_null(&b, fh);
                push_null(&b, fr);
                push_null(&b, za);
                push_null(&b, wa);
                continue;
            }
            double f = api_rad_s_to_hz(wd);
            push_num(&b, fh, f, "freq_hz");
            push_num(&b, fr, api_hz_to_rpm(f), "freq_rpm");
            push_num(&b, za, core_campbell_zeta(cb, t, i), "damping_ratio");
            push_str(&b, wa, core_whirl_name(core_campbell_whirl(cb, t, i)));
        }
    }
    cJSON *ca = arr(&b, root, "critical_speeds");
    size_t nc = core_campbell_n_critical(cb);
    for (size_t i = 0; i < nc && !b.rc; i++) {
        const core_critical_speed *c = core_campbell_critical(cb, i);
        snprintf(b.ctx, sizeof b.ctx, "critical speed %zu", i + 1);
        cJSON *o = push_obj(&b, ca);
        num(&b, o, "order", c->order);
        num(&b, o, "mode", (double)(c->track + 1));
        str(&b, o, "whirl", core_whirl_name(c->whirl));
        num(&b, o, "speed_rpm", api_rad_s_to_rpm(c->omega));
        num(&b, o, "freq_hz", api_rad_s_to_hz(c->wd));
    }
    return finish(&b, root, json);
}

/* ---- unbalance response ----------------------------------------------------------------- */

/* {"amplitude": [...], "phase_deg": [...]} of a complex amplitude over the speeds. */
typedef struct harm {
    cJSON *amp, *phase;
} harm;

static harm harmonic(jb *b, cJSON *obj, const char *key)
{
    cJSON *o = sub(b, obj, key);
    harm h = {arr(b, o, "amplitude"), arr(b, o, "phase_deg")};
    return h;
}

/* x(t) = Re(X e^{i w t}) = |X| cos(w t + arg X): the phase is arg X (API.md sign). */
static void harm_push(jb *b, harm h, double complex v)
{
    push_num(b, h.amp, cabs(v), "amplitude");
    push_num(b, h.phase, api_rad_to_deg(carg(v)), "phase_deg");
}

static const char *orbit_whirl(int dir)
{
    return dir > 0 ? "forward" : dir < 0 ? "backward" : "planar";
}

core_code api_result_unbalance(const core_unbalance *ub,
                               const core_model *model,
                               const double *speeds_rpm,
                               size_t n_points,
                               const api_result_point *points,
                               char **json,
                               core_err *err)
{
    jb b = {CORE_OK, err, ""};
    *json = NULL;
    size_t ns = core_unbalance_n_speeds(ub), n_nodes = core_model_n_nodes(model);
    for (size_t p = 0; p < n_points; p++)
        if (points[p].node >= n_nodes)
            return core_err_set(err, CORE_E_INVALID, "result",
                                "point '%.60s' names node %zu; the model has %zu nodes",
                                points[p].name, points[p].node, n_nodes);
    const core_unit *unit = core_model_unit(model);
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the sweep");
    cJSON *sa = arr(&b, root, "speed_rpm");
    for (size_t i = 0; i < ns; i++)
        push_num(&b, sa, speeds_rpm[i], "speed_rpm");
    nodes(&b, root, model);

    cJSON *pa = arr(&b, root, "points");
    for (size_t p = 0; p < n_points && !b.rc; p++) {
        size_t node = points[p].node;
        snprintf(b.ctx, sizeof b.ctx, "point '%.40s'", points[p].name);
        cJSON *o = push_obj(&b, pa);
        str(&b, o, "name", points[p].name);
        num(&b, o, "node", (double)node);
        num(&b, o, "z", core_model_node_z(model, node));
        harm hx = harmonic(&b, o, "x"), hy = harmonic(&b, o, "y");
        cJSON *maj = arr(&b, o, "major"), *min = arr(&b, o, "minor"), *wh = arr(&b, o, "whirl");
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

    cJSON *ba = arr(&b, root, "bearings");
    for (size_t j = 0; j < unit->n_bearings && !b.rc; j++) {
        char name[64];
        api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
        snprintf(b.ctx, sizeof b.ctx, "bearing '%.40s'", name);
        size_t node = core_model_bearing_node(model, j);
        cJSON *o = push_obj(&b, ba);
        str(&b, o, "name", name);
        num(&b, o, "node", (double)node);
        num(&b, o, "z", core_model_node_z(model, node));
        harm hx = harmonic(&b, o, "fx"), hy = harmonic(&b, o, "fy");
        cJSON *mx = arr(&b, o, "max");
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
    return finish(&b, root, json);
}

/* ---- static ----------------------------------------------------------------------------- */

static void rim_triple(jb *b, cJSON *root, const char *key, double hub, double top, double bot)
{
    cJSON *o = sub(b, root, key);
    num(b, o, "hub", hub);
    num(b, o, "rim_top", top);
    num(b, o, "rim_bottom", bot);
}

core_code api_result_static(const core_static_result *r,
                            const core_model *model,
                            double speed_rpm,
                            char **json,
                            core_err *err)
{
    jb b = {CORE_OK, err, ""};
    *json = NULL;
    size_t n_nodes = core_model_n_nodes(model);
    const core_unit *unit = core_model_unit(model);
    if (r->n_dof != core_model_n_dof(model) || r->n_bearings != unit->n_bearings ||
        r->modes->n_nodes != n_nodes)
        return core_err_set(err, CORE_E_INTERNAL, "result",
                            "the static result does not belong to this model");
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the stationary point");
    num(&b, root, "speed_rpm", speed_rpm);
    boolean(&b, root, "found", r->found);
    boolean(&b, root, "stable", r->stable);
    num(&b, root, "load_factor", r->load_factor);
    int touch = !r->found || fmax(r->ecc_rim_top, r->ecc_rim_bottom) >= 1.0 || r->ecc_hub >= 1.0;
    boolean(&b, root, "stator_contact", unit->has_generator && touch);
    rim_triple(&b, root, "eccentricity", r->ecc_hub, r->ecc_rim_top, r->ecc_rim_bottom);
    rim_triple(&b, root, "rotor_displacement", r->disp_hub, r->disp_rim_top, r->disp_rim_bottom);
    cJSON *mf = sub(&b, root, "magnetic_force");
    num(&b, mf, "fx", r->magnetic[0]);
    num(&b, mf, "fy", r->magnetic[1]);
    num(&b, mf, "mx", r->magnetic[2]);
    num(&b, mf, "my", r->magnetic[3]);
    num(&b, root, "max_real", r->modes->max_real);
    cJSON *ct = sub(&b, root, "continuation");
    num(&b, ct, "steps", (double)r->steps);
    num(&b, ct, "rejected", (double)r->rejected);
    num(&b, ct, "iterations", (double)r->iterations);
    if (unit->has_generator) {
        const core_generator *g = &unit->generator;
        cJSON *go = sub(&b, root, "generator");
        num(&b, go, "node", (double)core_model_generator_node(model));
        num(&b, go, "hub_z", core_model_node_z(model, core_model_generator_node(model)));
        num(&b, go, "rim_height", g->rim_height);
        num(&b, go, "rim_offset", g->rim_offset);
        num(&b, go, "air_gap", g->air_gap);
        cJSON *se = sub(&b, go, "stator_eccentricity");
        num(&b, se, "x", g->stator_ecc_x);
        num(&b, se, "y", g->stator_ecc_y);
    }
    if (unit->has_turbine) {
        size_t tn = core_model_turbine_node(model);
        cJSON *to = sub(&b, root, "turbine");
        num(&b, to, "node", (double)tn);
        num(&b, to, "z", core_model_node_z(model, tn));
        num(&b, to, "displacement", r->turbine_radius);
        num(&b, to, "clearance", unit->turbine.clearance);
        boolean(&b, to, "contact", r->turbine_contact);
    }
    cJSON *na = arr(&b, root, "nodes");
    for (size_t i = 0; i < n_nodes && !b.rc; i++) {
        snprintf(b.ctx, sizeof b.ctx, "node %zu", i);
        cJSON *o = push_obj(&b, na);
        num(&b, o, "index", (double)i);
        num(&b, o, "z", core_model_node_z(model, i));
        num(&b, o, "x", r->q[core_dof(i, CORE_DOF_X)]);
        num(&b, o, "y", r->q[core_dof(i, CORE_DOF_Y)]);
        num(&b, o, "rx", r->q[core_dof(i, CORE_DOF_RX)]);
        num(&b, o, "ry", r->q[core_dof(i, CORE_DOF_RY)]);
    }
    cJSON *ba = arr(&b, root, "bearing_loads");
    for (size_t j = 0; j < unit->n_bearings && !b.rc; j++) {
        char name[64];
        api_component_name(name, sizeof name, unit->bearings[j].name, "bearing", j);
        snprintf(b.ctx, sizeof b.ctx, "bearing '%.40s'", name);
        size_t node = core_model_bearing_node(model, j);
        double fx = r->bearing_load[2 * j], fy = r->bearing_load[2 * j + 1];
        cJSON *o = push_obj(&b, ba);
        str(&b, o, "name", name);
        num(&b, o, "node", (double)node);
        num(&b, o, "z", core_model_node_z(model, node));
        num(&b, o, "fx", fx);
        num(&b, o, "fy", fy);
        num(&b, o, "magnitude", hypot(fx, fy));
        num(&b, o, "direction_deg", api_rad_to_deg(atan2(fy, fx)));
    }
    modes_json(&b, root, r->modes, model);
    return finish(&b, root, json);
}
