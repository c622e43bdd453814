/* api/design_report.c — the printable design report (api/design_report.h).
 *
 * The analyses are ordinary jobs (api/job.h), run serially on one thread and rendered with the
 * plots of api/plot.h; the tables are read back from the result documents, so the report shows
 * exactly what the API would. Each SVG gets its own id prefix (clip paths are document-global
 * ids once several SVGs share one HTML page). Static / magnetic-pull stability and rub checks
 * are not part of it yet. */
#include "api/design_report.h"

#include <math.h>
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
    api_unit_destroy(u);
    if (!(rated > 0))
        return api_report_add(rep, API_E_SCHEMA, "/rated_speed_rpm",
                              "the design report needs the unit's rated speed");
    double top = runaway > 0 ? runaway : DR_TOP_FACTOR * fmax(rated, hi);
    char req[4][256];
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
    static const char *const what[4] = {"modal", "campbell", "ucs", "unbalance_response"};
    char *res[4] = {NULL};
    for (int i = 0; i < 4; i++)
        if (!(res[i] = run(unit_json, len, req[i], what[i], rep)))
            goto fail;
    cJSON *doc[4] = {NULL};
    for (int i = 0; i < 4; i++)
        doc[i] = cJSON_Parse(res[i]);
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
                     "Design report: ");
    api_buf_xml(&b, name);
    api_buf_puts(&b, "</title>\n");
    api_buf_puts(&b, style);
    api_buf_puts(&b, "</head><body>\n<h1>Rotor-dynamic design report: ");
    api_buf_xml(&b, name);
    api_buf_puts(&b, "</h1>\n<p>Input: ");
    api_buf_xml(&b, source ? source : "");
    api_buf_printf(&b,
                   ". Written by hydrorotor (design report of issue 17). Rated speed %.4g rpm; "
                   "operating range ",
                   rated);
    if (hi > 0)
        api_buf_printf(&b, "%.4g to %.4g rpm", lo, hi);
    else
        api_buf_puts(&b, "the rated speed");
    if (runaway > 0)
        api_buf_printf(&b, "; runaway speed %.4g rpm", runaway);
    api_buf_printf(&b, ". Analyses up to %.4g rpm.</p>\n", top);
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
    api_buf_puts(&b, "<p class=\"note\">Not in this report yet: the stationary point and "
                     "stability under magnetic pull (static) and turbine rub (transient).</p>\n"
                     "</body></html>\n");
    for (int i = 0; i < 4; i++) {
        cJSON_Delete(doc[i]);
        api_free(res[i]);
    }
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
