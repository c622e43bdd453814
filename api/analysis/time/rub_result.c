/* api/analysis/time/rub_result.c — result documents of `reduction`, `transient`, `bifurcation`
 * (api/analysis/time/rub_int.h). SI values bare, rpm / Hz in the names; node indices 0-based.
 *
 * reduction:
 *   {"speed_rpm": [...], "method": "guyan" | "irs" | "iterated_irs", "iterations",
 *    "n_dof_full", "n_dof_reduced",
 *    "masters": [{"dof", "node", "z", "coordinate": "x" | "y" | "rx" | "ry"}],
 *    "speeds": [{"speed_rpm",
 *                "modes": [{"index", "whirl",                       full model's, by wd
 *                           "full": {"freq_hz", "natural_freq_hz", "damping_ratio"},
 *                           "reduced": {... the same, or null when no reduced mode matches},
 *                           "error": {"natural_freq", "damped_freq", "damping_ratio"} | null}],
 *                "unmatched_reduced"}],                  reduced modes no full mode took
 *    "max_abs_error": {"natural_freq", "damped_freq", "damping_ratio"}}
 *   Matching (MODEL §7: by eigenvalue and whirl, not by sorted order): full mode j (in order)
 *   takes the unused reduced mode of compatible whirl (same family; mixed / planar are
 *   compatible with any) nearest in the complex plane, |lambda_r - lambda_f| / |lambda_f|,
 *   if that distance is below 1. Errors are signed relative errors (reduced - full) / full;
 *   for damping ratios with |zeta_full| <= 1e-9 (undamped units) the absolute difference.
 *
 * transient:
 *   {"speed_rpm", "speed_end_rpm" (a run-up / run-down only), "revolutions", "initial",
 *    "model": "full" | "reduced", "n_dof_integrated",
 *    "summary": {"revolutions", "max_contact_force" (N), "radius_max", "radius_min" (m),
 *                "contact_fraction", "backward_whirl_fraction", "min_slip_speed" (m/s, only
 *                with contact)},
 *    "run": {"duration" (s), "max_contact_force", "time_in_contact" (s), "impacts"},
 *    "integrator": {"steps", "rejected", "rhs_evaluations", "events"},
 *    "turbine": {"node", "z", "clearance"} (when the unit has one),
 *    "series": {"revolutions", "t": [...], "radius": [...], "contact_force": [...],
 *               "slip_speed": [...], "whirl": [...] (x y' - y x' of the turbine, m^2/s,
 *               > 0 forward), "points": [{"name", "node", "z", "x": [...], "y": [...],
 *               "vx": [...], "vy": [...]}]},
 *    "poincare": {"t": [...], "points": [{"name", "node", "x", "y", "vx", "vy"}]}}
 *   Series are the core's dense-output samples, equally spaced over the last
 *   series_revolutions; vx, vy there are central differences of the samples (one-sided at the
 *   ends; for the phase portrait), the Poincare velocities are the integrator's.
 *
 * bifurcation:
 *   {"speed_rpm": [...], "clearance", "transient_revolutions", "sections", "period_tolerance",
 *    "model", "first_contact_speed_rpm": rpm | null,
 *    "segments": [{"first", "last"}]                      speed indices, continuation within
 *    "speeds": [{"speed_rpm", "classification": "period-n" | "LoC", "period": n | null,
 *                "max_contact_force", "contact_fraction", "backward_whirl": bool,
 *                "backward_whirl_fraction", "radius_max", "radius_min",
 *                "poincare": {"x": [...], "y": [...]}}]}  turbine x, y / clearance
 *   backward_whirl is true when the turbine rubs (contact_fraction > 0) and x y' - y x' < 0
 *   for more than 1 % of the section window (the whirl indicator is taken about the ring
 *   centre: without contact an offset orbit gives negative values half of the time). */
#include <cjson/cJSON.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis/time/rub_int.h"
#include "api/json_build.h"
#include "api/units.h"
#include "core/eig.h"
#include "core/mem.h"
#include "core/transient.h"

#define BACKWARD_MIN_FRACTION 0.01

/* Array member key of n numbers v[i * stride] * scale. */
static void numbers(
    api_jb *b, cJSON *obj, const char *key, const double *v, size_t n, size_t stride, double scale)
{
    cJSON *a = api_jb_arr(b, obj, key);
    for (size_t i = 0; i < n && !b->rc; i++) {
        double x = v[i * stride] * scale;
        if (!api_jb_finite_ok(b, x, key))
            return;
        api_jb_push(b, a, cJSON_CreateNumber(x));
    }
}

/* ---- period ------------------------------------------------------------------------- */

int api_rub_period(const double *pts, size_t n, size_t dim, int max_p, double tol)
{
    if (n < 2)
        return 0;
    for (int p = 1; p <= max_p && (size_t)p * 2 <= n; p++) {
        int ok = 1;
        for (size_t k = 0; k + (size_t)p < n && ok; k++)
            for (size_t d = 0; d < dim && ok; d++)
                ok = fabs(pts[(k + (size_t)p) * dim + d] - pts[k * dim + d]) <= tol;
        if (ok)
            return p;
    }
    return 0;
}

/* ---- reduction ---------------------------------------------------------------------- */

static int whirl_compatible(int a, int b)
{
    int fa = a == CORE_WHIRL_FORWARD || a == CORE_WHIRL_BACKWARD;
    int fb = b == CORE_WHIRL_FORWARD || b == CORE_WHIRL_BACKWARD;
    return !fa || !fb || a == b;
}

static double complex lambda_of(const api_rub_mode *m)
{
    return -m->zeta * m->wn + I * m->wd;
}

static void mode_obj(api_jb *b, cJSON *o, const char *key, const api_rub_mode *m)
{
    cJSON *s = api_jb_sub(b, o, key);
    api_jb_num(b, s, "freq_hz", api_rad_s_to_hz(m->wd));
    api_jb_num(b, s, "natural_freq_hz", api_rad_s_to_hz(m->wn));
    api_jb_num(b, s, "damping_ratio", m->zeta);
}

core_code api_rub_result_reduction(const api_rub_reduction_out *o, cJSON **out, core_err *err)
{
    static const char *const coord[] = {"x", "y", "rx", "ry"};
    api_jb b = {CORE_OK, err, ""};
    unsigned char used[512];
    double maxe[3] = {0, 0, 0};
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the reduction");
    numbers(&b, root, "speed_rpm", o->speeds_rpm, o->n_speeds, 1, 1.0);
    api_jb_str(&b, root, "method", o->method);
    api_jb_num(&b, root, "iterations", (double)o->iterations);
    api_jb_num(&b, root, "n_dof_full", (double)core_model_n_dof(o->model));
    api_jb_num(&b, root, "n_dof_reduced", (double)o->n_master);
    cJSON *ma = api_jb_arr(&b, root, "masters");
    for (size_t j = 0; j < o->n_master && !b.rc; j++) {
        cJSON *e = api_jb_push_obj(&b, ma);
        size_t d = o->master[j], node = d / CORE_DOF_PER_NODE;
        const char *cd = d < core_model_n_shaft_dof(o->model) ? coord[d % CORE_DOF_PER_NODE] : "";
        const core_unit *un = core_model_unit(o->model);
        for (size_t k = 0; !cd[0] && k < un->n_bearings; k++) {
            size_t ds = core_model_support_dof(o->model, k);
            if (ds != (size_t)-1 && (d == ds || d == ds + 1)) {
                /* a bearing-support DOF: listed at its bearing's node */
                node = core_model_bearing_node(o->model, k);
                cd = d == ds ? "support_x" : "support_y";
            }
        }
        api_jb_num(&b, e, "dof", (double)d);
        api_jb_num(&b, e, "node", (double)node);
        api_jb_num(&b, e, "z", core_model_node_z(o->model, node));
        api_jb_str(&b, e, "coordinate", cd);
    }
    cJSON *sa = api_jb_arr(&b, root, "speeds");
    for (size_t i = 0; i < o->n_speeds && !b.rc; i++) {
        const api_rub_mode *full = o->full + i * o->cap, *red = o->red + i * o->cap;
        size_t nf = o->n_full[i] < o->n_modes ? o->n_full[i] : o->n_modes, nr = o->n_red[i];
        if (nr > sizeof used)
            nr = sizeof used;
        memset(used, 0, nr);
        cJSON *so = api_jb_push_obj(&b, sa);
        api_jb_num(&b, so, "speed_rpm", o->speeds_rpm[i]);
        cJSON *mo = api_jb_arr(&b, so, "modes");
        size_t n_used = 0;
        for (size_t j = 0; j < nf && !b.rc; j++) {
            snprintf(b.ctx, sizeof b.ctx, "mode %zu at %g rpm", j + 1, o->speeds_rpm[i]);
            double complex lf = lambda_of(&full[j]);
            size_t best = (size_t)-1;
            double bd = 1.0;
            for (size_t q = 0; q < nr; q++) {
                if (used[q] || !whirl_compatible(full[j].whirl, red[q].whirl))
                    continue;
                double d = cabs(lambda_of(&red[q]) - lf) / fmax(cabs(lf), 1e-300);
                if (d < bd) {
                    bd = d;
                    best = q;
                }
            }
            cJSON *e = api_jb_push_obj(&b, mo);
            api_jb_num(&b, e, "index", (double)(j + 1));
            api_jb_str(&b, e, "whirl", core_whirl_name((core_whirl)full[j].whirl));
            mode_obj(&b, e, "full", &full[j]);
            if (best == (size_t)-1) {
                api_jb_null(&b, e, "reduced");
                api_jb_null(&b, e, "error");
                continue;
            }
            used[best] = 1;
            n_used++;
            const api_rub_mode *r = &red[best];
            mode_obj(&b, e, "reduced", r);
            double en = (r->wn - full[j].wn) / full[j].wn, ed = (r->wd - full[j].wd) / full[j].wd;
            double ez = fabs(full[j].zeta) > 1e-9 ? (r->zeta - full[j].zeta) / fabs(full[j].zeta)
                                                  : r->zeta - full[j].zeta;
            cJSON *er = api_jb_sub(&b, e, "error");
            api_jb_num(&b, er, "natural_freq", en);
            api_jb_num(&b, er, "damped_freq", ed);
            api_jb_num(&b, er, "damping_ratio", ez);
            maxe[0] = fmax(maxe[0], fabs(en));
            maxe[1] = fmax(maxe[1], fabs(ed));
            maxe[2] = fmax(maxe[2], fabs(ez));
        }
        api_jb_num(&b, so, "unmatched_reduced", (double)(nr - n_used));
    }
    cJSON *me = api_jb_sub(&b, root, "max_abs_error");
    api_jb_num(&b, me, "natural_freq", maxe[0]);
    api_jb_num(&b, me, "damped_freq", maxe[1]);
    api_jb_num(&b, me, "damping_ratio", maxe[2]);
    return api_jb_take(&b, root, out);
}

/* ---- transient ---------------------------------------------------------------------- */

/* Derivative of samples v (stride) at equally spaced times t: central differences inside,
 * second-order one-sided ones at the ends (so the phase portrait's ends stay on the orbit). */
static void derivative(const double *t, const double *v, size_t stride, size_t n, double *out)
{
    for (size_t i = 0; i < n; i++) {
        if (n < 3) {
            out[i] = n == 2 && t[1] > t[0] ? (v[stride] - v[0]) / (t[1] - t[0]) : 0.0;
            continue;
        }
        double dt = (t[n - 1] - t[0]) / (double)(n - 1);
        if (!(dt > 0))
            out[i] = 0.0;
        else if (i == 0)
            out[i] = (-3 * v[0] + 4 * v[stride] - v[2 * stride]) / (2 * dt);
        else if (i + 1 == n)
            out[i] = (3 * v[i * stride] - 4 * v[(i - 1) * stride] + v[(i - 2) * stride]) / (2 * dt);
        else
            out[i] = (v[(i + 1) * stride] - v[(i - 1) * stride]) / (2 * dt);
    }
}

core_code api_rub_result_transient(const api_rub_transient_out *o, cJSON **out, core_err *err)
{
    api_jb b = {CORE_OK, err, ""};
    const core_transient_result *r = o->r;
    const core_unit *u = core_model_unit(o->model);
    size_t ns = r->n_samples, nsec = r->n_sections, nout = r->n_out;
    double *dv = core_malloc((ns ? ns : 1) * sizeof *dv);
    if (!dv)
        return core_err_set(err, CORE_E_NOMEM, "result", "out of memory writing the result");
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the transient");
    api_jb_num(&b, root, "speed_rpm", o->speed_rpm);
    if (o->speed_end_rpm > 0) /* a ramp: plots title it "ramp from -> to" */
        api_jb_num(&b, root, "speed_end_rpm", o->speed_end_rpm);
    api_jb_num(&b, root, "revolutions", o->revolutions);
    api_jb_str(&b, root, "initial", o->initial);
    api_jb_str(&b, root, "model", o->reduced ? "reduced" : "full");
    api_jb_num(&b, root, "n_dof_integrated", (double)r->n_red);
    cJSON *s = api_jb_sub(&b, root, "summary");
    api_jb_num(&b, s, "revolutions", (double)o->summary_revolutions);
    api_jb_num(&b, s, "max_contact_force", r->max_contact_force);
    api_jb_num(&b, s, "radius_max", r->radius_max);
    api_jb_num(&b, s, "radius_min", r->radius_min);
    api_jb_num(&b, s, "contact_fraction", r->contact_fraction);
    api_jb_num(&b, s, "backward_whirl_fraction", r->backward_fraction);
    if (r->contact_fraction > 0)
        api_jb_num(&b, s, "min_slip_speed", r->min_slip);
    cJSON *ru = api_jb_sub(&b, root, "run");
    api_jb_num(&b, ru, "duration", r->t_end);
    api_jb_num(&b, ru, "max_contact_force", r->max_contact_force_all);
    api_jb_num(&b, ru, "time_in_contact", r->time_in_contact);
    api_jb_num(&b, ru, "impacts", (double)r->impacts);
    cJSON *in = api_jb_sub(&b, root, "integrator");
    api_jb_num(&b, in, "steps", (double)r->steps);
    api_jb_num(&b, in, "rejected", (double)r->rejected);
    api_jb_num(&b, in, "rhs_evaluations", (double)r->n_rhs);
    api_jb_num(&b, in, "events", (double)r->events);
    if (u->has_turbine) {
        size_t tn = core_model_turbine_node(o->model);
        cJSON *t = api_jb_sub(&b, root, "turbine");
        api_jb_num(&b, t, "node", (double)tn);
        api_jb_num(&b, t, "z", core_model_node_z(o->model, tn));
        api_jb_num(&b, t, "clearance", u->turbine.clearance);
    }
    cJSON *se = api_jb_sub(&b, root, "series");
    api_jb_num(&b, se, "revolutions", o->series_revolutions);
    numbers(&b, se, "t", r->sample_t, ns, 1, 1.0);
    numbers(&b, se, "radius", r->sample_radius, ns, 1, 1.0);
    numbers(&b, se, "contact_force", r->sample_force, ns, 1, 1.0);
    numbers(&b, se, "slip_speed", r->sample_slip, ns, 1, 1.0);
    numbers(&b, se, "whirl", r->sample_whirl, ns, 1, 1.0);
    cJSON *pa = api_jb_arr(&b, se, "points");
    for (size_t k = 0; k < o->n_points && !b.rc; k++) {
        snprintf(b.ctx, sizeof b.ctx, "point '%.40s'", o->points[k].name);
        cJSON *e = api_jb_push_obj(&b, pa);
        api_jb_str(&b, e, "name", o->points[k].name);
        api_jb_num(&b, e, "node", (double)o->points[k].node);
        api_jb_num(&b, e, "z", o->points[k].z);
        numbers(&b, e, "x", r->sample_q + 2 * k, ns, nout, 1.0);
        numbers(&b, e, "y", r->sample_q + 2 * k + 1, ns, nout, 1.0);
        derivative(r->sample_t, r->sample_q + 2 * k, nout, ns, dv);
        numbers(&b, e, "vx", dv, ns, 1, 1.0);
        derivative(r->sample_t, r->sample_q + 2 * k + 1, nout, ns, dv);
        numbers(&b, e, "vy", dv, ns, 1, 1.0);
    }
    cJSON *po = api_jb_sub(&b, root, "poincare");
    numbers(&b, po, "t", r->section_t, nsec, 1, 1.0);
    cJSON *pp = api_jb_arr(&b, po, "points");
    for (size_t k = 0; k < o->n_points && !b.rc; k++) {
        cJSON *e = api_jb_push_obj(&b, pp);
        api_jb_str(&b, e, "name", o->points[k].name);
        api_jb_num(&b, e, "node", (double)o->points[k].node);
        numbers(&b, e, "x", r->section + 2 * k, nsec, 2 * nout, 1.0);
        numbers(&b, e, "y", r->section + 2 * k + 1, nsec, 2 * nout, 1.0);
        numbers(&b, e, "vx", r->section + nout + 2 * k, nsec, 2 * nout, 1.0);
        numbers(&b, e, "vy", r->section + nout + 2 * k + 1, nsec, 2 * nout, 1.0);
    }
    core_free(dv);
    return api_jb_take(&b, root, out);
}

/* ---- bifurcation -------------------------------------------------------------------- */

core_code api_rub_result_bifurcation(const api_rub_bifurcation_out *o, cJSON **out, core_err *err)
{
    api_jb b = {CORE_OK, err, ""};
    cJSON *root = cJSON_CreateObject();
    snprintf(b.ctx, sizeof b.ctx, "the bifurcation");
    numbers(&b, root, "speed_rpm", o->speeds_rpm, o->n_speeds, 1, 1.0);
    api_jb_num(&b, root, "clearance", o->clearance);
    api_jb_num(&b, root, "transient_revolutions", o->transient_revolutions);
    api_jb_num(&b, root, "sections", (double)o->sections);
    api_jb_num(&b, root, "period_tolerance", o->period_tol);
    api_jb_str(&b, root, "model", o->reduced ? "reduced" : "full");
    size_t first = (size_t)-1;
    for (size_t i = 0; i < o->n_speeds && first == (size_t)-1; i++)
        if (o->speeds[i].contact_fraction > 0)
            first = i;
    if (first == (size_t)-1)
        api_jb_null(&b, root, "first_contact_speed_rpm");
    else
        api_jb_num(&b, root, "first_contact_speed_rpm", o->speeds_rpm[first]);
    cJSON *sg = api_jb_arr(&b, root, "segments");
    for (size_t i = 0; i < o->n_speeds && !b.rc; i++) {
        if (!o->segment_start[i])
            continue;
        size_t j = i + 1;
        while (j < o->n_speeds && !o->segment_start[j])
            j++;
        cJSON *e = api_jb_push_obj(&b, sg);
        api_jb_num(&b, e, "first", (double)i);
        api_jb_num(&b, e, "last", (double)(j - 1));
    }
    cJSON *sa = api_jb_arr(&b, root, "speeds");
    for (size_t i = 0; i < o->n_speeds && !b.rc; i++) {
        const api_rub_speed *sp = &o->speeds[i];
        snprintf(b.ctx, sizeof b.ctx, "the speed %g rpm", o->speeds_rpm[i]);
        cJSON *e = api_jb_push_obj(&b, sa);
        api_jb_num(&b, e, "speed_rpm", o->speeds_rpm[i]);
        char cls[24];
        if (sp->period > 0)
            snprintf(cls, sizeof cls, "period-%d", sp->period);
        else
            snprintf(cls, sizeof cls, "LoC");
        api_jb_str(&b, e, "classification", cls);
        if (sp->period > 0)
            api_jb_num(&b, e, "period", (double)sp->period);
        else
            api_jb_null(&b, e, "period");
        api_jb_num(&b, e, "max_contact_force", sp->max_contact_force);
        api_jb_num(&b, e, "contact_fraction", sp->contact_fraction);
        /* about the ring centre, so only meaningful while rubbing: an offset orbit that does
         * not enclose the centre has x y' - y x' < 0 half of the time without whirling back */
        api_jb_bool(&b, e, "backward_whirl",
                    sp->backward_fraction > BACKWARD_MIN_FRACTION && sp->contact_fraction > 0);
        api_jb_num(&b, e, "backward_whirl_fraction", sp->backward_fraction);
        api_jb_num(&b, e, "radius_max", sp->radius_max);
        api_jb_num(&b, e, "radius_min", sp->radius_min);
        cJSON *p = api_jb_sub(&b, e, "poincare");
        numbers(&b, p, "x", sp->sec, sp->n_sec, 2, 1.0);
        numbers(&b, p, "y", sp->sec + 1, sp->n_sec, 2, 1.0);
    }
    return api_jb_take(&b, root, out);
}
