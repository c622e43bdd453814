/* api/analysis/design/design_report.c — the printable design report
 * (api/analysis/design/design_report.h).
 *
 * The analyses are ordinary jobs (api/job.h), run serially on one thread and rendered with the
 * plots of api/plot.h; the tables are read back from the result documents, so the report shows
 * exactly what the API would. Each SVG gets its own id prefix (clip paths are document-global
 * ids once several SVGs share one HTML page). Where the unit has them, the stationary point
 * under magnetic pull (static: hub offset, stability) and a rub check (turbine clearance
 * against the static offset plus the unbalance orbit at the runner) are tabulated from the same
 * analyses; those two are optional: when their analysis fails the report says why. */
#include "api/analysis/design/design_report.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/buf.h"
#include "api/job.h"
#include "api/plot.h"
#include "api/unit.h"
#include "api/units.h"
#include "core/mem.h"

#define DR_CAMPBELL_STEPS 101
#define DR_RESPONSE_STEPS 101
#define DR_TOP_FACTOR     1.3 /* speed range without a runaway speed: 1.3 x the top speed */

/* Run one job to its result (chunks serially); NULL with rep filled on failure. */
static char *run(const char *unit, size_t len, const char *req, const char *what, api_report *rep)
{
    api_job *job = NULL;
    char *out = NULL;
    core_err err;
    core_err_clear(&err);
    if (api_job_create(unit, len, req, strlen(req), &job, rep, NULL) != CORE_OK)
        return NULL;
    size_t n = api_job_max_chunks(job, 1);
    core_code rc = CORE_OK;
    for (size_t k = 0; k < n && rc == CORE_OK; k++)
        rc = api_job_run_chunk(job, k, n, NULL, NULL, &err);
    if (rc == CORE_OK)
        rc = api_job_finish(job, &out, &err);
    if (rc != CORE_OK)
        api_report_add(rep, rc, "", "the %s analysis failed: %s", what, err.detail);
    api_job_destroy(job);
    return out;
}

/* The plot, with its clip-path ids prefixed by id, into b (without the XML prolog). */
static void put_svg(api_buf *b,
                    const char *type,
                    const char *result,
                    const char *unit,
                    size_t ulen,
                    const char *plot,
                    size_t mode,
                    const char *id)
{
    char *svg = NULL;
    core_err err;
    core_err_clear(&err);
    if (!result ||
        api_plot_svg(type, result, strlen(result), unit, ulen, plot, mode, &svg, &err) != CORE_OK) {
        api_buf_printf(b, "<p class=\"note\">plot %s not available: ", plot);
        api_buf_xml(b, err.detail);
        api_buf_puts(b, "</p>\n");
        return;
    }
    const char *s = strstr(svg, "<svg");
    s = s ? s : svg;
    api_buf_puts(b, "<figure>");
    while (*s) {
        const char *a = strstr(s, "id=\"c"), *u = strstr(s, "url(#c");
        const char *next = a && (!u || a < u) ? a : u;
        if (!next) {
            api_buf_puts(b, s);
            break;
        }
        size_t skip = next == a ? 4 : 5; /* through the quote / the hash */
        api_buf_append(b, s, (size_t)(next - s) + skip);
        api_buf_printf(b, "%s-", id);
        s = next + skip;
    }
    api_buf_puts(b, "</figure>\n");
    api_free(svg);
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *str(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : "";
}

/* A table cell: v with prec decimals (fixed) or prec significant digits (!fixed). */
static void cell_num(api_buf *b, double v, int prec, int fixed)
{
    api_buf_puts(b, "<td>");
    if (isfinite(v) && fixed)
        api_buf_printf(b, "%.*f", prec, v);
    else if (isfinite(v))
        api_buf_printf(b, "%.*g", prec, v);
    else
        api_buf_puts(b, "&ndash;");
    api_buf_puts(b, "</td>");
}

static void modal_table(api_buf *b, const cJSON *res)
{
    api_buf_puts(b, "<table><tr><th>mode</th><th>frequency (Hz)</th><th>frequency (rpm)</th>"
                    "<th>damping ratio</th><th>log. decrement</th><th>whirl</th></tr>\n");
    const cJSON *m;
    int i = 0;
    cJSON_ArrayForEach(m, cJSON_GetObjectItemCaseSensitive(res, "modes"))
    {
        api_buf_printf(b, "<tr><td>%d</td>", ++i);
        cell_num(b, num(m, "freq_hz"), 3, 1);
        cell_num(b, num(m, "freq_rpm"), 1, 1);
        cell_num(b, num(m, "damping_ratio"), 4, 1);
        cell_num(b, num(m, "log_decrement"), 3, 1);
        api_buf_puts(b, "<td>");
        api_buf_xml(b, str(m, "whirl"));
        api_buf_puts(b, "</td></tr>\n");
    }
    api_buf_puts(b, "</table>\n");
}

static void margins_table(api_buf *b, const cJSON *res)
{
    const cJSON *sm = cJSON_GetObjectItemCaseSensitive(res, "separation_margins");
    if (!sm) {
        api_buf_puts(b, "<p class=\"note\">no separation margins (no rated speed)</p>\n");
        return;
    }
    const char *v = str(sm, "verdict");
    api_buf_printf(b, "<p>Verdict: <strong class=\"%s\">%s</strong> (", v, v);
    api_buf_xml(b, str(sm, "standard"));
    api_buf_puts(b, "; docs/separation_margins.md).");
    const cJSON *cov = cJSON_GetObjectItemCaseSensitive(sm, "covers_runaway");
    if (cJSON_IsFalse(cov))
        api_buf_puts(b,
                     " <strong class=\"fail\">The sweep did not reach the runaway speed.</strong>");
    api_buf_puts(b, "</p>\n<table><tr><th>order</th><th>whirl</th><th>critical speed (rpm)</th>"
                    "<th>amplification factor</th><th>region</th><th>margin (%)</th>"
                    "<th>required (%)</th><th>verdict</th></tr>\n");
    const cJSON *c, *list = cJSON_GetObjectItemCaseSensitive(sm, "critical_speeds");
    if (cJSON_GetArraySize(list) == 0)
        api_buf_printf(b, "<tr><td colspan=\"8\">no critical speed up to %.4g rpm</td></tr>\n",
                       num(sm, "campbell_to_rpm"));
    cJSON_ArrayForEach(c, list)
    {
        api_buf_puts(b, "<tr>");
        cell_num(b, num(c, "order"), 6, 0);
        api_buf_puts(b, "<td>");
        api_buf_xml(b, str(c, "whirl"));
        api_buf_puts(b, "</td>");
        cell_num(b, num(c, "speed_rpm"), 1, 1);
        cell_num(b, num(c, "amplification_factor"), 2, 1);
        api_buf_printf(b, "<td>%s</td>", str(c, "region"));
        cell_num(b, num(c, "margin_percent"), 1, 1);
        cell_num(b, num(c, "required_margin_percent"), 1, 1);
        api_buf_printf(b, "<td class=\"%s\">%s</td></tr>\n", str(c, "verdict"), str(c, "verdict"));
    }
    api_buf_puts(b, "</table>\n");
}

/* Largest amplitude of every bearing's force over the speeds, and at the speed nearest rated. */
static void bearing_table(api_buf *b, const cJSON *res, double rated)
{
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(res, "speed_rpm"), *e;
    int at = -1, i = 0;
    double best = INFINITY;
    cJSON_ArrayForEach(e, sp)
    {
        if (cJSON_IsNumber(e) && fabs(e->valuedouble - rated) < best) {
            best = fabs(e->valuedouble - rated);
            at = i;
        }
        i++;
    }
    api_buf_printf(b,
                   "<table><tr><th>bearing</th><th>largest force (N)</th><th>at (rpm)</th>"
                   "<th>force at %.4g rpm (N)</th></tr>\n",
                   rated);
    const cJSON *br;
    cJSON_ArrayForEach(br, cJSON_GetObjectItemCaseSensitive(res, "bearings"))
    {
        double mx = -1, mx_at = NAN, here = NAN;
        int k = 0;
        cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(br, "max"))
        {
            if (cJSON_IsNumber(e) && e->valuedouble > mx) {
                mx = e->valuedouble;
                const cJSON *s = cJSON_GetArrayItem(sp, k);
                mx_at = cJSON_IsNumber(s) ? s->valuedouble : NAN;
            }
            if (k == at && cJSON_IsNumber(e))
                here = e->valuedouble;
            k++;
        }
        api_buf_puts(b, "<tr><td>");
        api_buf_xml(b, str(br, "name"));
        api_buf_puts(b, "</td>");
        cell_num(b, mx >= 0 ? mx : NAN, 4, 0);
        cell_num(b, mx_at, 1, 1);
        cell_num(b, here, 4, 0);
        api_buf_puts(b, "</tr>\n");
    }
    api_buf_puts(b, "</table>\n");
}

/* One row of a two-column table: label, then the printf'd value. */
static void __attribute__((format(printf, 3, 4)))
kv_row(api_buf *b, const char *label, const char *fmt, ...)
{
    char v[200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(v, sizeof v, fmt, ap);
    va_end(ap);
    api_buf_puts(b, "<tr><th>");
    api_buf_xml(b, label);
    api_buf_puts(b, "</th><td>");
    api_buf_xml(b, v);
    api_buf_puts(b, "</td></tr>\n");
}

static const char *yes(int v)
{
    return v ? "yes" : "no";
}

static int is_true(const cJSON *o, const char *k)
{
    return cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, k));
}

/* The entry of array (objects with "z") nearest z; NULL when empty. */
static const cJSON *nearest_z(const cJSON *array, double z)
{
    const cJSON *e, *best = NULL;
    double d = INFINITY;
    cJSON_ArrayForEach(e, array) if (fabs(num(e, "z") - z) < d)
    {
        d = fabs(num(e, "z") - z);
        best = e;
    }
    return best;
}

/* The stationary point under the magnetic pull (static result st at the rated speed). */
static void pull_table(api_buf *b, const cJSON *st, double air_gap)
{
    const cJSON *ecc = cJSON_GetObjectItemCaseSensitive(st, "eccentricity");
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(st, "magnetic_force");
    int found = is_true(st, "found"), stable = is_true(st, "stable");
    int contact = is_true(st, "stator_contact"), pass = found && stable && !contact;
    api_buf_printf(b,
                   "<p>Verdict: <strong class=\"%s\">%s</strong> (a stationary point "
                   "exists, is stable and keeps the rotor off the stator).</p>\n<table>",
                   pass ? "pass" : "fail", pass ? "pass" : "fail");
    kv_row(b, "stationary point found", "%s (load factor %.3g)", yes(found),
           num(st, "load_factor"));
    kv_row(b, "stable", "%s (largest real part of the eigenvalues %.4g 1/s)", yes(stable),
           num(st, "max_real"));
    kv_row(b, "stator contact", "%s", yes(contact));
    /* both are ratios to the air gap (api/result.c "static") */
    double off = num(cJSON_GetObjectItemCaseSensitive(st, "rotor_displacement"), "hub");
    kv_row(b, "hub offset", "%.4g mm (%.3g %% of the air gap %.4g mm)", 1e3 * off * air_gap,
           100.0 * off, 1e3 * air_gap);
    kv_row(b, "air-gap eccentricity, hub / rim top / rim bottom", "%.3g / %.3g / %.3g %%",
           100.0 * num(ecc, "hub"), 100.0 * num(ecc, "rim_top"), 100.0 * num(ecc, "rim_bottom"));
    kv_row(b, "magnetic pull on the rotor", "%.4g kN", 1e-3 * hypot(num(f, "fx"), num(f, "fy")));
    api_buf_puts(b, "</table>\n");
}

/* Rub: the runner's static offset (st) plus its unbalance orbit's semi-major axis (ub, the
 * point nearest the turbine) against the clearance, at the rated speed and at the worst speed
 * of the sweep. */
static void
rub_table(api_buf *b, const cJSON *st, const cJSON *ub, double tz, double clearance, double rated)
{
    const cJSON *tu = cJSON_GetObjectItemCaseSensitive(st, "turbine");
    const cJSON *pt = nearest_z(cJSON_GetObjectItemCaseSensitive(ub, "points"), tz);
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(ub, "speed_rpm"), *e;
    double off = num(tu, "displacement");
    double worst = -1, worst_at = NAN, here = NAN, d_best = INFINITY;
    int k = 0;
    const cJSON *major = cJSON_GetObjectItemCaseSensitive(pt, "major"); /* NULL pt: NULL */
    cJSON_ArrayForEach(e, major)
    {
        const cJSON *sv = cJSON_GetArrayItem(sp, k++);
        double rpm = cJSON_IsNumber(sv) ? sv->valuedouble : NAN;
        if (cJSON_IsNumber(e) && e->valuedouble > worst) {
            worst = e->valuedouble;
            worst_at = rpm;
        }
        if (cJSON_IsNumber(e) && fabs(rpm - rated) < d_best) {
            d_best = fabs(rpm - rated);
            here = e->valuedouble;
        }
    }
    double total = off + worst, margin = clearance - total;
    int pass = isfinite(margin) && margin > 0;
    api_buf_printf(b,
                   "<p>Verdict: <strong class=\"%s\">%s</strong> (static offset plus the "
                   "largest unbalance orbit stay inside the clearance).</p>\n<table>",
                   pass ? "pass" : "fail", pass ? "pass" : "fail");
    kv_row(b, "runner clearance", "%.4g mm", 1e3 * clearance);
    kv_row(b, "static offset at the runner", "%.4g mm (z = %.4g m, %.4g rpm%s)", 1e3 * off,
           num(tu, "z"), rated, is_true(tu, "contact") ? ", in contact" : "");
    kv_row(b, "unbalance orbit semi-major axis", "%.4g mm at %.4g rpm; largest %.4g mm at %.4g rpm",
           1e3 * here, rated, 1e3 * (worst >= 0 ? worst : NAN), worst_at);
    kv_row(b, "response point", "%s (z = %.4g m)", pt ? str(pt, "name") : "none",
           pt ? num(pt, "z") : NAN);
    kv_row(b, "static offset + largest orbit", "%.4g mm", 1e3 * total);
    kv_row(b, "margin to the clearance", "%.4g mm (%.3g %% of the clearance)", 1e3 * margin,
           100.0 * margin / clearance);
    api_buf_puts(b, "</table>\n");
}

static const char style[] =
    "<style>\n"
    "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;margin:2em auto;max-width:60em;"
    "color:#222}\n"
    "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #999;margin-top:1.6em}\n"
    "table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #bbb;padding:.2em .6em;"
    "text-align:right}th{background:#eee}td:first-child{text-align:left}\n"
    "figure{margin:.6em 0}figure svg{max-width:100%;height:auto}\n"
    ".pass{color:#176b2c}.fail{color:#b03030}.not_assessed{color:#777}.note{color:#666}\n"
    "@media print{body{margin:0;max-width:none}h2{page-break-after:avoid}"
    "figure,table{page-break-inside:avoid}}\n"
    "</style>\n";

/* The requests of the report's four analyses at the rated speed and up to top (rpm): modal,
 * campbell, ucs, unbalance_response. */
static void sub_requests(char req[4][256], double rated, double top)
{
    snprintf(req[0], sizeof req[0], "{\"type\":\"modal\",\"speed_rpm\":%.17g,\"modes\":8}", rated);
    snprintf(req[1], sizeof req[1],
             "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":%.17g,\"steps\":%d},"
             "\"modes\":8,\"orders\":[1]}",
             top, DR_CAMPBELL_STEPS);
    snprintf(req[2], sizeof req[2],
             "{\"type\":\"ucs\",\"stiffness\":{\"from\":1e7,\"to\":1e11,\"steps\":61},\"modes\":4,"
             "\"speed_rpm\":{\"from\":0,\"to\":%.17g,\"steps\":31}}",
             top);
    snprintf(req[3], sizeof req[3],
             "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":%.17g,\"to\":%.17g,"
             "\"steps\":%d}}",
             top / DR_RESPONSE_STEPS, top, DR_RESPONSE_STEPS);
}

/* The document's head (title, style) and its first paragraph: the input, the speeds. */
static void put_head(api_buf *b,
                     const char *name,
                     const char *source,
                     double rated,
                     double lo,
                     double hi,
                     double runaway,
                     double top)
{
    api_buf_puts(b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
                    "Design report: ");
    api_buf_xml(b, name);
    api_buf_puts(b, "</title>\n");
    api_buf_puts(b, style);
    api_buf_puts(b, "</head><body>\n<h1>Rotor-dynamic design report: ");
    api_buf_xml(b, name);
    api_buf_puts(b, "</h1>\n<p>Input: ");
    api_buf_xml(b, source ? source : "");
    api_buf_printf(b,
                   ". Written by hydrorotor (design report of issue 17). Rated speed %.4g rpm; "
                   "operating range ",
                   rated);
    if (hi > 0)
        api_buf_printf(b, "%.4g to %.4g rpm", lo, hi);
    else
        api_buf_puts(b, "the rated speed");
    if (runaway > 0)
        api_buf_printf(b, "; runaway speed %.4g rpm", runaway);
    api_buf_printf(b, ". Analyses up to %.4g rpm.</p>\n", top);
}

core_code api_design_report(
    const char *unit_json, size_t len, const char *source, char **html, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    *html = NULL;
    api_unit *u = NULL;
    if (api_unit_parse(unit_json, len, &u, rep) != CORE_OK)
        return rep->code;
    double rated = api_rad_s_to_rpm(api_unit_core(u)->rated_speed), lo, hi, runaway;
    api_unit_design_speeds(u, &lo, &hi, &runaway);
    char name[160];
    snprintf(name, sizeof name, "%s", api_unit_name(u));
    const core_unit *cu = api_unit_core(u);
    int has_pull = cu->has_generator && cu->generator.model != CORE_UMP_NONE;
    int has_rub = cu->has_turbine && cu->turbine.clearance > 0;
    double air_gap = cu->generator.air_gap, tz = cu->turbine.z, clearance = cu->turbine.clearance;
    api_unit_destroy(u);
    if (!(rated > 0))
        return api_report_add(rep, API_E_SCHEMA, "/rated_speed_rpm",
                              "the design report needs the unit's rated speed");
    double top = runaway > 0 ? runaway : DR_TOP_FACTOR * fmax(rated, hi);
    char req[4][256];
    sub_requests(req, rated, top);
    static const char *const what[4] = {"modal", "campbell", "ucs", "unbalance_response"};
    char *res[4] = {NULL};
    for (int i = 0; i < 4; i++)
        if (!(res[i] = run(unit_json, len, req[i], what[i], rep)))
            goto fail;
    cJSON *doc[4] = {NULL};
    for (int i = 0; i < 4; i++)
        doc[i] = cJSON_Parse(res[i]);
    /* optional: the stationary point at the rated speed (pull stability, the rub's offset) */
    char *st_res = NULL;
    cJSON *st = NULL;
    api_report *st_rep = has_pull || has_rub ? core_malloc(sizeof *st_rep) : NULL;
    if (st_rep) {
        char st_req[128];
        api_report_init(st_rep);
        snprintf(st_req, sizeof st_req, "{\"type\":\"static\",\"speed_rpm\":%.17g}", rated);
        st_res = run(unit_json, len, st_req, "static", st_rep);
        st = cJSON_Parse(st_res ? st_res : "");
    }
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    put_head(&b, name, source, rated, lo, hi, runaway, top);
    api_buf_printf(&b, "<h2>Unit and first mode at %.4g rpm</h2>\n", rated);
    put_svg(&b, "modal", res[0], unit_json, len, "mode-shape", 1, "m1");
    api_buf_printf(&b, "<h2>Natural frequencies at %.4g rpm</h2>\n", rated);
    modal_table(&b, doc[0]);
    api_buf_puts(&b, "<h2>Campbell diagram and critical speeds</h2>\n");
    put_svg(&b, "campbell", res[1], unit_json, len, "campbell", 0, "pc");
    margins_table(&b, doc[1]);
    api_buf_puts(&b, "<h2>Undamped critical speed map</h2>\n");
    put_svg(&b, "ucs", res[2], unit_json, len, "ucs", 0, "ucs");
    api_buf_puts(&b, "<h2>Unbalance response and bearing loads</h2>\n");
    put_svg(&b, "unbalance_response", res[3], unit_json, len, "bearing-forces", 0, "bf");
    bearing_table(&b, doc[3], rated);
    if (has_pull || has_rub) {
        api_buf_printf(&b, "<h2>Stationary point at %.4g rpm</h2>\n", rated);
        if (!st) {
            api_buf_puts(&b, "<p class=\"note fail\">The static analysis failed: ");
            api_buf_xml(&b, st_rep && st_rep->n ? st_rep->errors[0].detail : "out of memory");
            api_buf_puts(&b, "</p>\n");
        } else {
            put_svg(&b, "static", st_res, unit_json, len, "static-deflection", 0, "st");
        }
    }
    if (has_pull && st) {
        api_buf_puts(&b, "<h2>Magnetic pull: stationary point and its stability</h2>\n");
        pull_table(&b, st, air_gap);
    }
    if (has_rub && st) {
        api_buf_puts(&b, "<h2>Rub check at the turbine runner</h2>\n");
        rub_table(&b, st, doc[3], tz, clearance, rated);
    }
    api_buf_puts(&b, "</body></html>\n");
    for (int i = 0; i < 4; i++) {
        cJSON_Delete(doc[i]);
        api_free(res[i]);
    }
    cJSON_Delete(st);
    api_free(st_res);
    core_free(st_rep);
    core_err err;
    core_err_clear(&err);
    if (api_buf_take(&b, html, "report", &err) != CORE_OK)
        return api_report_add(rep, err.code, "", "%s", err.detail);
    return CORE_OK;
fail:
    for (int i = 0; i < 4; i++)
        api_free(res[i]);
    return rep->code ? rep->code : CORE_E_INTERNAL;
}
