/* api/analysis/sweep/sweep_result.c — the result document of a `sweep`
 * (api/analysis/sweep/sweep_int.h):
 *
 *   {"type": "sweep", "analysis": "static" | "modal", "speed_rpm": N, "modes": n,
 *    "parameters": [{"pointer": p | "pointers": [...], "values": [...]}, ...],
 *    "shape": [n0, n1],                       (n1 = 1 for one parameter)
 *    "counts": {"stable", "unstable", "no_stationary_point", "invalid"},
 *    "points": [{"index": [i0, i1], "values": [v0, v1], "valid": true,
 *                "found": bool, "stable": bool,
 *                "max_real": rad/s | null, "min_damping_ratio": 1 | null,
 *                "frequencies_hz": [...],
 *                static only: "load_factor", "rotor_displacement" (D's e', |q_hub| / dR),
 *                  "eccentricity" (air gap at the hub / dR),
 *                  "rim_displacement": {"top", "bottom"} (/ dR), "bearing_loads": [N, ...]}
 *               | {"index", "values", "valid": false, "reason": "..."}]}
 * points are flat i0 + n0 i1 (the first parameter fastest). null stands for a number that
 * does not exist (no stationary point in a modal sweep, no modes). */
#include <math.h>
#include <string.h>

#include "api/analysis/sweep/sweep_int.h"
#include "api/job.h"
#include "api/json_build.h"
#include "core/mem.h"

typedef struct jb {
    int oom;
} jb;

static cJSON *chk(jb *b, cJSON *x)
{
    if (!x)
        b->oom = 1;
    return x;
}

static void num(jb *b, cJSON *o, const char *k, double v)
{
    if (!o)
        return;
    chk(b, isfinite(v) ? cJSON_AddNumberToObject(o, k, v) : cJSON_AddNullToObject(o, k));
}

static void push_num(jb *b, cJSON *a, double v)
{
    cJSON *x = chk(b, isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull());
    if (x && a && !cJSON_AddItemToArray(a, x)) {
        cJSON_Delete(x);
        b->oom = 1;
    }
}

static cJSON *arr(jb *b, cJSON *o, const char *k)
{
    return o ? chk(b, cJSON_AddArrayToObject(o, k)) : NULL;
}

static void boolean(jb *b, cJSON *o, const char *k, int v)
{
    if (o)
        chk(b, cJSON_AddBoolToObject(o, k, v));
}

core_code
api_sweep_result(const api_sweep_request *r, const api_sweep_point *pts, cJSON **out, core_err *err)
{
    *out = NULL;
    jb b = {0};
    cJSON *root = chk(&b, cJSON_CreateObject());
    size_t n0 = r->p[0].n, n1 = r->n_params == 2 ? r->p[1].n : 1;
    if (root) {
        chk(&b, cJSON_AddStringToObject(root, "type", "sweep"));
        chk(&b, cJSON_AddStringToObject(root, "analysis", api_analysis_name(r->analysis)));
        num(&b, root, "speed_rpm", r->speed_rpm);
        num(&b, root, "modes", (double)r->n_modes);
    }
    cJSON *params = arr(&b, root, "parameters");
    for (size_t i = 0; params && i < r->n_params; i++) {
        cJSON *p = chk(&b, cJSON_CreateObject());
        if (!p || !cJSON_AddItemToArray(params, p)) {
            cJSON_Delete(p);
            b.oom = 1;
            break;
        }
        if (!r->p[i].list) {
            chk(&b, cJSON_AddStringToObject(p, "pointer", r->p[i].pointer[0]));
        } else {
            cJSON *pl = arr(&b, p, "pointers");
            for (size_t j = 0; pl && j < r->p[i].n_ptr; j++) {
                cJSON *s = chk(&b, cJSON_CreateString(r->p[i].pointer[j]));
                if (s && !cJSON_AddItemToArray(pl, s)) {
                    cJSON_Delete(s);
                    b.oom = 1;
                }
            }
        }
        cJSON *v = arr(&b, p, "values");
        for (size_t j = 0; v && j < r->p[i].n; j++)
            push_num(&b, v, r->p[i].values[j]);
    }
    cJSON *shape = arr(&b, root, "shape");
    push_num(&b, shape, (double)n0);
    push_num(&b, shape, (double)n1);
    size_t c_st = 0, c_un = 0, c_nf = 0, c_inv = 0;
    for (size_t p = 0; p < n0 * n1; p++) {
        if (!pts[p].valid)
            c_inv++;
        else if (!pts[p].found)
            c_nf++;
        else if (pts[p].stable)
            c_st++;
        else
            c_un++;
    }
    cJSON *counts = root ? chk(&b, cJSON_AddObjectToObject(root, "counts")) : NULL;
    num(&b, counts, "stable", (double)c_st);
    num(&b, counts, "unstable", (double)c_un);
    num(&b, counts, "no_stationary_point", (double)c_nf);
    num(&b, counts, "invalid", (double)c_inv);
    cJSON *points = arr(&b, root, "points");
    for (size_t p = 0; points && !b.oom && p < n0 * n1; p++) {
        const api_sweep_point *pt = &pts[p];
        size_t idx[2] = {p % n0, p / n0};
        cJSON *o = chk(&b, cJSON_CreateObject());
        if (!o || !cJSON_AddItemToArray(points, o)) {
            cJSON_Delete(o);
            b.oom = 1;
            break;
        }
        cJSON *ix = arr(&b, o, "index"), *vs = arr(&b, o, "values");
        for (size_t i = 0; i < r->n_params; i++) {
            push_num(&b, ix, (double)idx[i]);
            push_num(&b, vs, r->p[i].values[idx[i]]);
        }
        boolean(&b, o, "valid", pt->valid);
        if (!pt->valid) {
            chk(&b, cJSON_AddStringToObject(o, "reason", pt->reason));
            continue;
        }
        boolean(&b, o, "found", pt->found);
        boolean(&b, o, "stable", pt->stable);
        num(&b, o, "max_real", pt->max_real);
        num(&b, o, "min_damping_ratio", pt->min_zeta);
        cJSON *f = arr(&b, o, "frequencies_hz");
        for (size_t i = 0; i < pt->n_freq; i++)
            push_num(&b, f, pt->freq_hz[i]);
        if (r->analysis != API_ANALYSIS_STATIC)
            continue;
        num(&b, o, "load_factor", pt->load_factor);
        num(&b, o, "rotor_displacement", pt->disp_hub);
        num(&b, o, "eccentricity", pt->ecc_hub);
        cJSON *rim = chk(&b, cJSON_AddObjectToObject(o, "rim_displacement"));
        num(&b, rim, "top", pt->disp_rim_top);
        num(&b, rim, "bottom", pt->disp_rim_bottom);
        cJSON *bl = arr(&b, o, "bearing_loads");
        for (size_t i = 0; i < pt->n_brg; i++)
            push_num(&b, bl, pt->brg_load[i]);
    }
    if (b.oom) {
        cJSON_Delete(root);
        return core_err_set(err, CORE_E_NOMEM, "result", "out of memory");
    }
    *out = root;
    return CORE_OK;
}
