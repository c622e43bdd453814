/* api/job_bearing.c — geometry bearings in a job (api/bearing_int.h): the coefficient tables
 * every analysis uses, the bearing_coefficients analysis and the "bearing_coefficients"
 * member of modal, campbell and unbalance_response results.
 *
 * Speeds: the job's speeds, sorted and without repeats. Each geometry bearing is solved at
 * them in ascending order (the solvers warm-start from the previous speed); every speed below
 * the bearing's min_speed is solved once, at min_speed, and listed as clamped. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis.h"
#include "api/bearing_int.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/result.h"
#include "api/units.h"
#include "core/bearing_load.h"
#include "core/mem.h"

/* ---- request ------------------------------------------------------------------------- */

/* Bearing index by its name as results use it (own name, else "bearing N"); n if none. */
static size_t find_bearing(const core_unit *u, const char *name)
{
    char def[64];
    for (size_t i = 0; i < u->n_bearings; i++) {
        api_component_name(def, sizeof def, u->bearings[i].name, "bearing", i);
        if (strcmp(def, name) == 0)
            return i;
    }
    return u->n_bearings;
}

int api_bearing_request_parse(const cJSON *root,
                              const api_unit *unit,
                              api_request *req,
                              api_report *rep)
{
    static const char *const allowed[] = {"type", "speed_rpm", "bearing", "frequency_dependent"};
    api_json_check_members(root, "", allowed, 4, rep);
    const core_unit *u = api_unit_core(unit);
    req->brg_all = 1;
    const char *name = NULL;
    if (api_json_get_string(root, "", "bearing", API_OPTIONAL, CORE_NAME_MAX - 1, &name, rep) ==
            API_GOT_OK &&
        u) {
        size_t i = find_bearing(u, name);
        if (i == u->n_bearings)
            api_json_error(rep, "", "bearing", "unknown bearing '%.60s'", name);
        else if (!u->bearings[i].geometry)
            api_json_error(rep, "", "bearing",
                           "bearing '%.60s' has typed coefficients, not a geometry to compute "
                           "them from",
                           name);
        req->brg_all = 0;
        req->brg_index = i;
    } else if (u && !name) {
        size_t n = 0;
        for (size_t i = 0; i < u->n_bearings; i++)
            n += u->bearings[i].geometry != NULL;
        if (n == 0)
            api_json_error(rep, "", "type",
                           "the unit has no bearing with a geometry to compute coefficients for");
    }
    const cJSON *fd = cJSON_GetObjectItemCaseSensitive(root, "frequency_dependent");
    if (fd && !cJSON_IsBool(fd))
        api_json_error(rep, "", "frequency_dependent", "must be true or false");
    req->frequency_dependent = fd && cJSON_IsTrue(fd);
    return 0;
}

/* The first geometry bearing of unit without typed coefficients; n_bearings if none. */
static size_t untyped_geometry(const api_unit *unit)
{
    const core_unit *u = api_unit_core(unit);
    size_t i = 0;
    while (u && i < u->n_bearings && !(u->bearings[i].geometry && !api_unit_bearing_typed(unit, i)))
        i++;
    return u ? i : 0;
}

static core_code untyped_error(const api_unit *unit, size_t b, api_report *rep)
{
    char nm[64];
    api_component_name(nm, sizeof nm, api_unit_core(unit)->bearings[b].name, "bearing", b);
    return api_json_error(
        rep, "", "bearings",
        "is 'typed' but bearing '%s' (/bearings/%zu of the unit) has a geometry and no "
        "typed coefficients (give k or speed_table beside its geometry, or use "
        "'computed')",
        nm, b);
}

int api_bearing_source_parse(cJSON *root, const api_unit *unit, api_request *req, api_report *rep)
{
    req->bearings = API_BEARINGS_COMPUTED;
    const char *src = NULL;
    if (api_json_get_string(root, "", "bearings", API_OPTIONAL, 0, &src, rep) == API_GOT_OK) {
        if (strcmp(src, "typed") == 0)
            req->bearings = API_BEARINGS_TYPED;
        else if (strcmp(src, "computed") != 0)
            api_json_error(rep, "", "bearings", "must be 'computed' or 'typed' (got '%.60s')", src);
    }
    cJSON_Delete(cJSON_DetachItemFromObjectCaseSensitive(root, "bearings"));
    const core_unit *u = api_unit_core(unit);
    size_t b = untyped_geometry(unit);
    if (req->bearings == API_BEARINGS_TYPED && u && b < u->n_bearings)
        untyped_error(unit, b, rep);
    return 0;
}

/* ---- job ----------------------------------------------------------------------------- */

void api_bearing_job_destroy(api_bearing_job *bj)
{
    if (!bj)
        return;
    for (size_t i = 0; i < bj->n_ent; i++) {
        core_free(bj->ent[i].res);
        core_free(bj->ent[i].clamped);
        core_free(bj->ent[i].solved);
    }
    for (size_t f = 0; f < bj->n_films; f++)
        core_free(bj->films[f].p);
    core_free(bj->films);
    core_free(bj->ent);
    core_free(bj->omega);
    core_free(bj->rpm);
    core_free(bj);
}

/* The job's speeds sorted ascending without repeats (insertion sort: at most API_MAX_SPEEDS). */
static core_code make_speeds(api_bearing_job *bj, const api_request *req)
{
    size_t n = req->n_speeds;
    bj->omega = core_malloc((n ? n : 1) * sizeof *bj->omega);
    bj->rpm = core_malloc((n ? n : 1) * sizeof *bj->rpm);
    if (!bj->omega || !bj->rpm)
        return CORE_E_NOMEM;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        double w = req->omegas[i];
        size_t j = m;
        while (j > 0 && bj->omega[j - 1] > w)
            j--;
        if (j > 0 && bj->omega[j - 1] == w)
            continue;
        memmove(bj->omega + j + 1, bj->omega + j, (m - j) * sizeof *bj->omega);
        memmove(bj->rpm + j + 1, bj->rpm + j, (m - j) * sizeof *bj->rpm);
        bj->omega[j] = w;
        bj->rpm[j] = req->speeds_rpm[i];
        m++;
    }
    bj->n_rows = m;
    return CORE_OK;
}

static const char *bearing_name(const api_bearing_job *bj, size_t b, char *buf, size_t n)
{
    api_component_name(buf, n, api_unit_core(bj->unit)->bearings[b].name, "bearing", b);
    return buf;
}

/* Keep the pressure field of ev's last solve (entry 0, last speed). */
static core_code keep_pressure(api_bearing_job *bj, const core_bearing_eval *ev, core_err *err)
{
    size_t nf = core_bearing_eval_n_films(ev);
    bj->films = core_calloc(nf ? nf : 1, sizeof *bj->films);
    if (!bj->films)
        return core_err_set(err, CORE_E_NOMEM, "bearing", "out of memory for the pressure field");
    bj->n_films = nf;
    for (size_t f = 0; f < nf; f++) {
        brg_film *fl = &bj->films[f];
        core_code rc = core_bearing_eval_pressure(ev, f, NULL, 0, &fl->nt, &fl->nz, &fl->theta0,
                                                  &fl->arc, err);
        if (rc != CORE_OK)
            return rc;
        size_t cells = fl->nt * fl->nz;
        fl->p = core_malloc((cells > 0 ? cells : 1) * sizeof *fl->p);
        if (!fl->p)
            return core_err_set(err, CORE_E_NOMEM, "bearing", "out of memory for the pressure");
        rc = core_bearing_eval_pressure(ev, f, fl->p, fl->nt, NULL, NULL, NULL, NULL, err);
        if (rc != CORE_OK)
            return rc;
    }
    return CORE_OK;
}

/* Solve entry e at every speed row; err names the bearing and speed on failure. */
static core_code solve_entry(api_bearing_job *bj,
                             size_t e,
                             core_progress_fn progress,
                             void *ctx,
                             double done0,
                             double share,
                             core_err *err)
{
    brg_entry *en = &bj->ent[e];
    const core_bearing_geom *g = api_unit_core(bj->unit)->bearings[en->bearing].geometry;
    char nm[64];
    bearing_name(bj, en->bearing, nm, sizeof nm);
    core_err local;
    core_err_clear(&local);
    core_code rc = CORE_OK;
    core_bearing_eval *ev = core_bearing_eval_create(g, NULL, &local);
    if (!ev) {
        rc = local.code ? local.code : CORE_E_NOMEM;
        core_err_set(err, rc, "bearing", "bearing '%s': %s", nm, local.detail);
        goto exit;
    }
    if (!bj->analysis) {
        /* coefficients for an analysis: the adaptive table (solved at a subset of the speeds,
         * interpolated to CORE_BEARING_TABLE_RTOL in between, core/bearing_geom.h) */
        size_t bad = 0;
        rc = core_bearing_eval_table(ev, bj->n_rows, bj->omega, CORE_BEARING_TABLE_RTOL, en->res,
                                     en->clamped, en->solved, &bad, &local);
        if (rc != CORE_OK)
            core_err_set(err, rc, "bearing", "bearing '%s' at %g rpm: %s", nm,
                         bad < bj->n_rows && bj->omega[bad] < g->min_speed
                             ? api_rad_s_to_rpm(g->min_speed)
                             : (bad < bj->n_rows ? bj->rpm[bad] : 0.0),
                         local.detail);
        goto exit;
    }
    int have_low = 0;
    size_t low = 0;
    for (size_t r = 0; r < bj->n_rows; r++) {
        int clamped = bj->omega[r] < g->min_speed;
        if (clamped && have_low) { /* the same film state as the first clamped speed */
            en->res[r] = en->res[low];
            en->clamped[r] = 1;
            continue;
        }
        rc = core_bearing_eval_solve(ev, bj->omega[r], bj->added_mass, &en->res[r], &clamped,
                                     &local);
        if (rc != CORE_OK) {
            core_err_set(err, rc, "bearing", "bearing '%s' at %g rpm: %s", nm,
                         clamped ? api_rad_s_to_rpm(g->min_speed) : bj->rpm[r], local.detail);
            goto exit;
        }
        en->clamped[r] = (unsigned char)clamped;
        en->solved[r] = 1;
        if (clamped) {
            have_low = 1;
            low = r;
        }
        if (progress && progress(ctx, done0 + share * (double)(r + 1) / (double)bj->n_rows)) {
            rc = core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
            goto exit;
        }
    }
    if (bj->analysis && e == 0) {
        bj->length = g->kind == CORE_BEARING_KIND_PLAIN ? g->plain.length : g->tilt.length;
        rc = keep_pressure(bj, ev, err);
    }
exit:
    core_bearing_eval_destroy(ev);
    return rc;
}

/* 1 when a geometry bearing of u takes its load from the static solution. */
static int any_static_load(const core_unit *u)
{
    for (size_t i = 0; i < u->n_bearings; i++)
        if (core_bearing_load_from_static(u, i))
            return 1;
    return 0;
}

/* Units with static-load bearings ("load": {"from": "static"}): the loads depend on all
 * bearings jointly, so every geometry bearing is solved at every speed row, in ascending
 * order, by the coupled iteration of core/bearing_load.h (each row warm-started from the
 * previous row's loads); no adaptive table. The entries copy their bearing's rows. On failure
 * *bad is the bearing whose solve failed (n_bearings: the rotor's static problem) and err
 * names it and the speed. */
static core_code
solve_coupled(api_bearing_job *bj, core_progress_fn progress, void *ctx, size_t *bad, core_err *err)
{
    const core_unit *u = api_unit_core(bj->unit);
    size_t nb = u->n_bearings;
    *bad = nb;
    core_err local;
    core_err_clear(&local);
    char nm[64];
    core_code rc = CORE_OK;
    core_bearing_load_ws *lws = NULL;
    core_bearing_eval **ev = core_calloc(nb ? nb : 1, sizeof *ev);
    core_bearing_result *res = core_calloc(nb ? nb : 1, sizeof *res);
    int *cl = core_calloc(nb ? nb : 1, sizeof *cl);
    if (!ev || !res || !cl) {
        rc = core_err_set(err, CORE_E_NOMEM, "bearing", "out of memory for the bearings");
        goto exit;
    }
    for (size_t b = 0; b < nb; b++) {
        if (!u->bearings[b].geometry)
            continue;
        ev[b] = core_bearing_eval_create(u->bearings[b].geometry, NULL, &local);
        if (!ev[b]) {
            *bad = b;
            rc = local.code ? local.code : CORE_E_NOMEM;
            core_err_set(err, rc, "bearing", "bearing '%s': %s", bearing_name(bj, b, nm, sizeof nm),
                         local.detail);
            goto exit;
        }
    }
    lws = core_bearing_load_ws_create(u, &local);
    if (!lws) {
        rc = local.code ? local.code : CORE_E_NOMEM;
        core_err_set(err, rc, "bearing", "%s", local.detail);
        goto exit;
    }
    for (size_t r = 0; r < bj->n_rows; r++) {
        size_t fail = nb;
        rc = core_bearing_load_solve(lws, ev, bj->omega[r], r > 0, bj->added_mass, NULL, res, cl,
                                     NULL, &fail, &local);
        if (rc != CORE_OK) {
            *bad = fail;
            if (fail < nb)
                core_err_set(err, rc, "bearing",
                             "bearing '%s' at %g rpm (load from the static solution): %s",
                             bearing_name(bj, fail, nm, sizeof nm), bj->rpm[r], local.detail);
            else
                core_err_set(err, rc, "bearing", "static bearing loads at %g rpm: %s", bj->rpm[r],
                             local.detail);
            goto exit;
        }
        for (size_t e = 0; e < bj->n_ent; e++) {
            brg_entry *en = &bj->ent[e];
            en->res[r] = res[en->bearing];
            en->clamped[r] = (unsigned char)(cl[en->bearing] != 0);
            en->solved[r] = 1;
        }
        if (progress && progress(ctx, (double)(r + 1) / (double)bj->n_rows)) {
            rc = core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
            goto exit;
        }
    }
    if (bj->analysis && bj->n_ent > 0) {
        const core_bearing_geom *g = u->bearings[bj->ent[0].bearing].geometry;
        bj->length = g->kind == CORE_BEARING_KIND_PLAIN ? g->plain.length : g->tilt.length;
        rc = keep_pressure(bj, ev[bj->ent[0].bearing], err);
    }
exit:
    core_bearing_load_ws_destroy(lws);
    for (size_t b = 0; ev && b < nb; b++)
        core_bearing_eval_destroy(ev[b]);
    core_free(cl);
    core_free(res);
    core_free(ev);
    return rc;
}

static core_code alloc_entries(api_bearing_job *bj, const api_request *req)
{
    const core_unit *u = api_unit_core(bj->unit);
    bj->ent = core_calloc(u->n_bearings ? u->n_bearings : 1, sizeof *bj->ent);
    if (!bj->ent)
        return CORE_E_NOMEM;
    for (size_t i = 0; i < u->n_bearings; i++) {
        if (!u->bearings[i].geometry)
            continue;
        if (bj->analysis && !req->brg_all && i != req->brg_index)
            continue;
        brg_entry *en = &bj->ent[bj->n_ent++];
        en->bearing = i;
        en->res = core_calloc(bj->n_rows ? bj->n_rows : 1, sizeof *en->res);
        en->clamped = core_calloc(bj->n_rows ? bj->n_rows : 1, 1);
        en->solved = core_calloc(bj->n_rows ? bj->n_rows : 1, 1);
        if (!en->res || !en->clamped || !en->solved)
            return CORE_E_NOMEM;
    }
    return CORE_OK;
}

/* Rows of entry en as a speed table at the requested speeds. */
static core_code install_table(api_bearing_job *bj, api_unit *unit, const brg_entry *en)
{
    core_bearing_coef *rows = core_malloc(bj->n_rows * sizeof *rows);
    if (!rows)
        return CORE_E_NOMEM;
    for (size_t r = 0; r < bj->n_rows; r++) {
        rows[r] = en->res[r].coef;
        rows[r].omega = bj->omega[r];
    }
    return api_unit_set_bearing_table(unit, en->bearing, rows, bj->n_rows);
}

core_code api_bearing_job_create(api_unit *unit,
                                 const api_request *req,
                                 core_model **model,
                                 api_bearing_job **out,
                                 api_report *rep)
{
    *out = NULL;
    const core_unit *u = api_unit_core(unit);
    int analysis = req->type == API_ANALYSIS_BEARING_COEFFICIENTS;
    size_t n_geom = 0;
    for (size_t i = 0; i < u->n_bearings; i++)
        n_geom += u->bearings[i].geometry != NULL;
    if (n_geom == 0 && !analysis)
        return CORE_OK;
    if (!analysis && req->bearings == API_BEARINGS_TYPED) {
        /* the model was built from the typed coefficients; nothing to compute or report */
        size_t b = untyped_geometry(unit);
        if (b < u->n_bearings) /* a sweep's edited unit may have lost them */
            return untyped_error(unit, b, rep);
        return CORE_OK;
    }
    core_code rc = CORE_OK;
    core_err e;
    core_err_clear(&e);
    core_model *m2 = NULL;
    api_bearing_job *bj = core_calloc(1, sizeof *bj);
    if (!bj)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    bj->unit = unit;
    bj->analysis = analysis;
    bj->added_mass = analysis && req->frequency_dependent;
    if (make_speeds(bj, req) != CORE_OK || alloc_entries(bj, req) != CORE_OK) {
        rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        goto fail;
    }
    if (analysis) {
        *out = bj;
        return CORE_OK;
    }
    int coupled = any_static_load(u);
    if (coupled) {
        size_t bad = u->n_bearings;
        rc = solve_coupled(bj, NULL, NULL, &bad, &e);
        if (rc != CORE_OK) {
            char ptr[API_PTR_MAX];
            if (bad < u->n_bearings)
                snprintf(ptr, sizeof ptr, "/bearings/%zu/geometry", bad);
            else
                snprintf(ptr, sizeof ptr, "/bearings");
            rc = api_report_add(rep, rc == CORE_E_NOMEM ? CORE_E_NOMEM : CORE_E_INVALID, ptr, "%s",
                                e.detail);
            goto fail;
        }
    }
    for (size_t k = 0; k < bj->n_ent; k++) {
        rc = coupled ? CORE_OK : solve_entry(bj, k, NULL, NULL, 0, 0, &e);
        if (rc != CORE_OK) {
            char ptr[API_PTR_MAX];
            snprintf(ptr, sizeof ptr, "/bearings/%zu/geometry", bj->ent[k].bearing);
            /* a bearing that finds no equilibrium is a unit the job cannot analyse: 422 */
            rc = api_report_add(rep, rc == CORE_E_NOMEM ? CORE_E_NOMEM : CORE_E_INVALID, ptr, "%s",
                                e.detail);
            goto fail;
        }
        rc = install_table(bj, unit, &bj->ent[k]);
        if (rc != CORE_OK) {
            rc = api_report_add(rep, rc, "", "could not install the bearing coefficients");
            goto fail;
        }
    }
    rc = core_model_create(u, &m2, &e);
    if (rc != CORE_OK) {
        rc = api_report_add(rep, rc, "", "%s", e.detail);
        goto fail;
    }
    core_model_destroy(*model);
    *model = m2;
    *out = bj;
    return CORE_OK;
fail:
    api_bearing_job_destroy(bj);
    return rc != CORE_OK ? rc : CORE_E_INTERNAL;
}

size_t api_bearing_job_max_chunks(const api_bearing_job *bj, size_t max_chunks)
{
    if (!bj || any_static_load(api_unit_core(bj->unit)))
        return 1;
    return api_chunks_clamp(bj->n_ent, max_chunks);
}

void api_bearing_job_chunk_entries(
    const api_bearing_job *bj, size_t k, size_t n_chunks, size_t *e0, size_t *e1)
{
    if (any_static_load(api_unit_core(bj->unit))) { /* the loads couple every bearing */
        *e0 = k == 0 ? 0 : bj->n_ent;
        *e1 = bj->n_ent;
    } else {
        api_chunk_range(bj->n_ent, k, n_chunks, e0, e1);
    }
}

core_code api_bearing_job_run(api_bearing_job *bj,
                              size_t k,
                              size_t n_chunks,
                              core_progress_fn progress,
                              void *ctx,
                              core_err *err)
{
    if (!bj || !bj->analysis)
        return core_err_set(err, CORE_E_INTERNAL, "api_bearing_job_run", "not a bearing job");
    size_t e0, e1;
    api_bearing_job_chunk_entries(bj, k, n_chunks, &e0, &e1);
    int coupled = any_static_load(api_unit_core(bj->unit));
    if (e0 == e1 || (coupled && api_bearing_job_complete(bj)))
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    if (coupled) {
        size_t bad = 0;
        core_code rc = solve_coupled(bj, progress, ctx, &bad, err);
        for (size_t e = 0; e < bj->n_ent && rc == CORE_OK; e++)
            bj->ent[e].done = 1;
        return rc;
    }
    /* whole bearings, each warm-started along its own speeds: no bearing's rows depend on the
     * split */
    double share = 1.0 / (double)(e1 - e0);
    for (size_t e = e0; e < e1; e++) {
        if (bj->ent[e].done)
            continue;
        core_code rc = solve_entry(bj, e, progress, ctx, share * (double)(e - e0), share, err);
        if (rc != CORE_OK)
            return rc;
        bj->ent[e].done = 1;
    }
    return CORE_OK;
}

int api_bearing_job_complete(const api_bearing_job *bj)
{
    for (size_t e = 0; e < bj->n_ent; e++)
        if (!bj->ent[e].done)
            return 0;
    return bj->analysis;
}

/* ---- JSON ---------------------------------------------------------------------------- */

typedef struct jw {
    int oom;
    int nonfinite;
} jw;

static void jnum(jw *w, cJSON *obj, const char *key, double v)
{
    if (!isfinite(v))
        w->nonfinite = 1;
    if (!cJSON_AddNumberToObject(obj, key, isfinite(v) ? v : 0))
        w->oom = 1;
}

static void jpush(jw *w, cJSON *arr, double v)
{
    if (!isfinite(v))
        w->nonfinite = 1;
    cJSON *n = cJSON_CreateNumber(isfinite(v) ? v : 0);
    if (!n || !cJSON_AddItemToArray(arr, n)) {
        cJSON_Delete(n);
        w->oom = 1;
    }
}

static cJSON *jarr(jw *w, cJSON *obj, const char *key)
{
    cJSON *a = obj ? cJSON_AddArrayToObject(obj, key) : NULL;
    if (!a)
        w->oom = 1;
    return a;
}

/* [[xx, xy], [yx, yy]] appended to arr. */
static void jmat(jw *w, cJSON *arr, const double m[2][2])
{
    cJSON *a = cJSON_CreateArray();
    if (!a || !cJSON_AddItemToArray(arr, a)) {
        cJSON_Delete(a);
        w->oom = 1;
        return;
    }
    for (int r = 0; r < 2; r++) {
        cJSON *row = cJSON_CreateArray();
        if (!row || !cJSON_AddItemToArray(a, row)) {
            cJSON_Delete(row);
            w->oom = 1;
            return;
        }
        jpush(w, row, m[r][0]);
        jpush(w, row, m[r][1]);
    }
}

/* "geometry": the drawing data of the bearing (api/plot/bearing_layout.c), SI and degrees. */
static void geometry_json(jw *w, cJSON *o, const core_bearing_geom *g)
{
    cJSON *go = cJSON_AddObjectToObject(o, "geometry");
    if (!go) {
        w->oom = 1;
        return;
    }
    if (g->kind == CORE_BEARING_KIND_PLAIN) {
        jnum(w, go, "diameter", g->plain.diameter);
        jnum(w, go, "length", g->plain.length);
        jnum(w, go, "radial_clearance", g->plain.clearance);
        return;
    }
    jnum(w, go, "diameter", g->tilt.diameter);
    jnum(w, go, "length", g->tilt.length);
    jnum(w, go, "radial_clearance", g->tilt.clearance);
    jnum(w, go, "pads", (double)g->tilt.pads);
    jnum(w, go, "pad_arc_deg", api_rad_to_deg(g->tilt.pad_arc));
    jnum(w, go, "pivot_offset", g->tilt.pivot_offset);
    jnum(w, go, "preload", g->tilt.preload);
    jnum(w, go, "first_pivot_deg", api_rad_to_deg(g->tilt.first_pivot));
}

/* One bearing's coefficients at every speed row. */
static void entry_json(jw *w, const api_bearing_job *bj, const brg_entry *en, cJSON *arr)
{
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(arr, o)) {
        cJSON_Delete(o);
        w->oom = 1;
        return;
    }
    const core_bearing_geom *g = api_unit_core(bj->unit)->bearings[en->bearing].geometry;
    char nm[64];
    bearing_name(bj, en->bearing, nm, sizeof nm);
    int plain = g->kind == CORE_BEARING_KIND_PLAIN;
    if (!cJSON_AddStringToObject(o, "name", nm) ||
        !cJSON_AddStringToObject(o, "type", plain ? "plain" : "tilting_pad"))
        w->oom = 1;
    if (plain && !cJSON_AddStringToObject(o, "model",
                                          g->plain.model == CORE_PLAIN_SHORT ? "short" : "finite"))
        w->oom = 1;
    jnum(w, o, "min_speed_rpm", api_rad_s_to_rpm(g->min_speed));
    if (g->load_from_static && !cJSON_AddStringToObject(o, "load_from", "static"))
        w->oom = 1; /* "load" rows are the reactions of the rotor's static solution */
    geometry_json(w, o, g);
    cJSON *cl = jarr(w, o, "clamped_speeds_rpm");
    /* analyses other than bearing_coefficients get interpolated rows (api/bearing_int.h) */
    cJSON *sv = bj->analysis ? NULL : jarr(w, o, "solved_speeds_rpm");
    cJSON *sp = jarr(w, o, "speed_rpm");
    cJSON *ld = jarr(w, o, "load");
    cJSON *ecc = jarr(w, o, "eccentricity_ratio");
    cJSON *att = jarr(w, o, "attitude_deg");
    cJSON *hm = jarr(w, o, "min_film_thickness");
    cJSON *pm = jarr(w, o, "max_pressure");
    cJSON *pl = jarr(w, o, "power_loss");
    cJSON *k = jarr(w, o, "k");
    cJSON *c = jarr(w, o, "c");
    cJSON *m = jarr(w, o, "m");
    if (w->oom)
        return;
    for (size_t r = 0; r < bj->n_rows && !w->oom; r++) {
        const core_bearing_result *res = &en->res[r];
        if (en->clamped[r])
            jpush(w, cl, bj->rpm[r]);
        if (sv && en->solved[r])
            jpush(w, sv, bj->rpm[r]);
        jpush(w, sp, bj->rpm[r]);
        cJSON *xy = cJSON_CreateArray();
        if (!xy || !cJSON_AddItemToArray(ld, xy)) {
            cJSON_Delete(xy);
            w->oom = 1;
            break;
        }
        jpush(w, xy, res->load[0]);
        jpush(w, xy, res->load[1]);
        jpush(w, ecc, res->eccentricity_ratio);
        jpush(w, att, api_rad_to_deg(res->attitude));
        jpush(w, hm, res->min_film);
        jpush(w, pm, res->max_pressure);
        jpush(w, pl, res->power_loss);
        jmat(w, k, res->coef.k);
        jmat(w, c, res->coef.c);
        jmat(w, m, res->coef.m);
    }
}

/* root as the result (*out), or NULL with the error (and root deleted). */
static core_code take_doc(jw *w, cJSON *root, cJSON **out, core_err *err)
{
    *out = NULL;
    core_code rc = CORE_OK;
    if (w->oom || !root)
        rc = core_err_set(err, CORE_E_NOMEM, "result", "out of memory writing the result");
    else if (w->nonfinite)
        rc = core_err_set(err, CORE_E_NONFINITE, "result", "a bearing coefficient is not finite");
    if (rc != CORE_OK)
        cJSON_Delete(root);
    else
        *out = root;
    return rc;
}

static void pressure_json(jw *w, const api_bearing_job *bj, cJSON *root)
{
    if (bj->n_ent == 0 || bj->n_films == 0 || bj->n_rows == 0)
        return;
    cJSON *p = cJSON_AddObjectToObject(root, "pressure");
    if (!p) {
        w->oom = 1;
        return;
    }
    char nm[64];
    if (!cJSON_AddStringToObject(p, "bearing", bearing_name(bj, bj->ent[0].bearing, nm, sizeof nm)))
        w->oom = 1;
    size_t last = bj->n_rows - 1;
    jnum(w, p, "speed_rpm", bj->rpm[last]);
    jnum(w, p, "length", bj->length);
    cJSON *films = jarr(w, p, "films");
    for (size_t f = 0; f < bj->n_films && !w->oom; f++) {
        const brg_film *fl = &bj->films[f];
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(films, o)) {
            cJSON_Delete(o);
            w->oom = 1;
            return;
        }
        jnum(w, o, "theta0_deg", api_rad_to_deg(fl->theta0));
        jnum(w, o, "arc_deg", api_rad_to_deg(fl->arc));
        jnum(w, o, "n_theta", (double)fl->nt);
        jnum(w, o, "n_z", (double)fl->nz);
        cJSON *rows = jarr(w, o, "p"); /* one row per axial node, z from -L/2 to L/2 */
        for (size_t j = 0; j < fl->nz && !w->oom; j++) {
            cJSON *row = cJSON_CreateArray();
            if (!row || !cJSON_AddItemToArray(rows, row)) {
                cJSON_Delete(row);
                w->oom = 1;
                return;
            }
            for (size_t i = 0; i < fl->nt; i++)
                jpush(w, row, fl->p[i + j * fl->nt]);
        }
    }
}

core_code api_bearing_job_finish(const api_bearing_job *bj, cJSON **out, core_err *err)
{
    *out = NULL;
    if (!bj || !api_bearing_job_complete(bj))
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                            "the bearing coefficients have not been computed");
    jw w = {0, 0};
    cJSON *root = cJSON_CreateObject();
    if (root) {
        cJSON *sp = jarr(&w, root, "speed_rpm");
        for (size_t r = 0; r < bj->n_rows && !w.oom; r++)
            jpush(&w, sp, bj->rpm[r]);
        if (!cJSON_AddBoolToObject(root, "frequency_dependent", bj->added_mass))
            w.oom = 1;
        cJSON *arr = jarr(&w, root, "bearings");
        for (size_t e = 0; e < bj->n_ent && !w.oom; e++)
            entry_json(&w, bj, &bj->ent[e], arr);
        if (!w.oom)
            pressure_json(&w, bj, root);
    }
    return take_doc(&w, root, out, err);
}

core_code api_bearing_job_annotate(const api_bearing_job *bj, cJSON *result, core_err *err)
{
    if (!bj || bj->analysis || bj->n_ent == 0 || !result)
        return CORE_OK;
    if (!cJSON_IsObject(result))
        return core_err_set(err, CORE_E_INTERNAL, "result", "the result is not a JSON object");
    jw w = {0, 0};
    cJSON *arr = cJSON_CreateArray();
    for (size_t e = 0; arr && e < bj->n_ent && !w.oom; e++)
        entry_json(&w, bj, &bj->ent[e], arr);
    cJSON *member = NULL;
    core_code rc = take_doc(&w, arr, &member, err);
    if (rc == CORE_OK && !cJSON_AddItemToObject(result, "bearing_coefficients", member)) {
        cJSON_Delete(member);
        rc = core_err_set(err, CORE_E_NOMEM, "result", "out of memory writing the result");
    }
    return rc;
}
