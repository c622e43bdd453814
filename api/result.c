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
 *   arrays are parallel to speed_rpm. */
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
    cJSON *ma = arr(&b, root, "modes");
    for (size_t m = 0; m < modes->n_modes && !b.rc; m++) {
        const core_mode *md = &modes->modes[m];
        snprintf(b.ctx, sizeof b.ctx, "mode %zu", m + 1);
        cJSON *o = push_obj(&b, ma);
        double f = api_rad_s_to_hz(md->wd);
        num(&b, o, "index", (double)(m + 1));
        num(&b, o, "freq_hz", f);
        num(&b, o, "freq_rpm", api_hz_to_rpm(f));
        num(&b, o, "natural_freq_hz", api_rad_s_to_hz(md->wn));
        num(&b, o, "damping_ratio", md->zeta);
        num(&b, o, "log_decrement", md->logdec);
        str(&b, o, "whirl", core_whirl_name(md->whirl));
        num(&b, o, "whirl_ratio", md->whirl_ratio);
        cJSON *sa = arr(&b, o, "shape");
        for (size_t i = 0; i < n_nodes && !b.rc; i++) {
            cJSON *e = push_obj(&b, sa);
            num(&b, e, "z", core_model_node_z(model, i));
            cplx(&b, e, "x", md->shape[core_dof(i, CORE_DOF_X)]);
            cplx(&b, e, "y", md->shape[core_dof(i, CORE_DOF_Y)]);
            cplx(&b, e, "rx", md->shape[core_dof(i, CORE_DOF_RX)]);
            cplx(&b, e, "ry", md->shape[core_dof(i, CORE_DOF_RY)]);
            num(&b, e, "whirl_ratio", md->node_whirl_ratio[i]);
        }
    }
    cJSON *oa = arr(&b, root, "overdamped");
    for (size_t j = 0; j < modes->n_overdamped && !b.rc; j++) {
        double complex l = modes->overdamped[j];
        double mag = cabs(l);
        snprintf(b.ctx, sizeof b.ctx, "overdamped root %zu", j + 1);
        cJSON *o = push_obj(&b, oa);
        num(&b, o, "sigma", creal(l));
        num(&b, o, "natural_freq_hz", api_rad_s_to_hz(mag));
        num(&b, o, "damping_ratio", mag > 0 ? -creal(l) / mag : 1.0);
    }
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
