/* api/plot/frf.c — the "frf" plots and table (api/analysis/design/frf.c).
 *
 * "frf": Bode diagram, log amplitude (top) and phase in degrees (bottom) over the excitation
 * frequency, one colour per output; "frf-nyquist": Im H against Re H per output, a dot at the
 * lowest frequency and an arrow in the direction of rising frequency. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/limits.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

/* Output o's array key of a frf result as n numbers (core_free), or NULL. */
static double *out_numbers(const cJSON *o, const char *key, size_t n, core_err *err)
{
    return api_json_numbers(api_json_arr(o, key), n, err);
}

static void out_label(const cJSON *o, char *lab, size_t n)
{
    const char *at = api_json_str(o, "at"), *dir = api_json_str(o, "direction");
    snprintf(lab, n, "%.50s %s", at ? at : "?", dir ? dir : "?");
}

/* One renderer, long on purpose (one drawing read top to bottom — read the outputs, then the
 * Nyquist panel or the two Bode panels — whose steps share the scaled data, axes and panel; split
 * further they would pass a dozen locals around) */
static core_code frf(const api_plot_in *in, int nyquist, char **svg, core_err *err)
{
    *svg = NULL;
    const cJSON *fa = api_json_arr(in->result, "frequency_hz");
    const cJSON *outs = api_json_arr(in->result, "outputs");
    size_t nf = (size_t)cJSON_GetArraySize(fa), no = (size_t)cJSON_GetArraySize(outs);
    if (!fa || nf < 2 || !outs || no == 0)
        return api_plot_bad_result(err, "frequency_hz and outputs arrays");
    double *f = api_json_numbers(fa, nf, err);
    double *a = f ? core_malloc(2 * no * nf * sizeof *a) : NULL;
    if (!a) {
        core_free(f);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    double *b = a + no * nf; /* phase (Bode) or Im (Nyquist) */
    size_t o = 0;
    const cJSON *e;
    core_code rc = CORE_OK;
    double alo = INFINITY, ahi = 0, blo = INFINITY, bhi = -INFINITY;
    cJSON_ArrayForEach(e, outs)
    {
        double *x = out_numbers(e, nyquist ? "re" : "amplitude", nf, err);
        double *y = x ? out_numbers(e, nyquist ? "im" : "phase_deg", nf, err) : NULL;
        if (!y) {
            core_free(x);
            rc = CORE_E_NOMEM;
            break;
        }
        for (size_t i = 0; i < nf; i++) {
            a[o * nf + i] = x[i];
            b[o * nf + i] = y[i];
            if (isfinite(x[i]) && (nyquist || x[i] > 0)) {
                alo = fmin(alo, x[i]);
                ahi = fmax(ahi, x[i]);
            }
            if (isfinite(y[i])) {
                blo = fmin(blo, y[i]);
                bhi = fmax(bhi, y[i]);
            }
        }
        core_free(x);
        core_free(y);
        o++;
    }
    if (rc == CORE_OK && !(ahi > alo || (nyquist && isfinite(alo))))
        rc = api_plot_bad_result(err, "response values");
    if (rc != CORE_OK) {
        core_free(a);
        core_free(f);
        return rc == CORE_E_NOMEM ? core_err_set(err, rc, "plot", "out of memory") : rc;
    }
    const cJSON *in_o = cJSON_GetObjectItemCaseSensitive(in->result, "input");
    char in_lab[96], title[200], lab[72];
    out_label(in_o, in_lab, sizeof in_lab);
    snprintf(title, sizeof title, "%s from a unit force at %s, %.4g rpm",
             nyquist ? "Nyquist diagram" : "Frequency response", in_lab,
             api_json_num(in->result, "speed_rpm"));
    api_svg_fit_text(title, 15, API_SVG_WIDTH - 40);
    const char *unit = api_json_str(cJSON_GetArrayItem(outs, 0), "unit");
    api_legend lg;
    api_legend_init(&lg);
    api_svg s;
    char ytitle[64];
    if (nyquist) {
        api_panel p = {.x0 = 90, .y0 = 60, .w = API_SVG_WIDTH - 90 - 200, .h = 380};
        api_axis_nice(&p.x, alo, ahi, 6);
        api_axis_nice(&p.y, blo, bhi, 6);
        api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, in->unit->name);
        snprintf(ytitle, sizeof ytitle, "Im H (%s)", unit ? unit : "");
        snprintf(lab, sizeof lab, "Re H (%s)", unit ? unit : "");
        api_svg_axes(&s, &p, lab, ytitle);
        api_svg_clip_begin(&s, &p, "nyquist", NULL, NULL);
        for (size_t k = 0; k < o; k++) {
            api_style st = {api_color(API_FAMILY_SERIES, k), 1.8, NULL, NULL, 0};
            api_svg_polyline(&s, &p, nf, a + k * nf, b + k * nf, &st, 1);
            api_svg_marker(&s, &p, a[k * nf], b[k * nf], API_MARKER_CIRCLE, 5, st.stroke,
                           st.stroke);
            out_label(cJSON_GetArrayItem(outs, (int)k), lab, sizeof lab);
            api_legend_add(&lg, lab, &st, API_MARKER_NONE, NULL);
        }
        api_svg_group_end(&s);
        api_svg_legend(&s, &lg, p.x0 + p.w + 12, p.y0, 180, p.h);
    } else {
        double top = 60, gap = 40, ph = (API_SVG_HEIGHT + 100 - top - 50 - gap) / 2;
        api_panel pa = {.x0 = 90, .y0 = top, .w = API_SVG_WIDTH - 90 - 200, .h = ph};
        api_panel pp = pa;
        pp.y0 = top + ph + gap;
        api_axis_nice(&pa.x, f[0], f[nf - 1], 7);
        pp.x = pa.x;
        api_axis_log(&pa.y, alo, ahi);
        api_axis_nice(&pp.y, -180, 180, 5);
        pp.y.lo = -180;
        pp.y.hi = 180;
        pp.y.step = 90;
        api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT + 100, title, in->unit->name);
        snprintf(ytitle, sizeof ytitle, "|H| (%s)", unit ? unit : "");
        api_svg_axes(&s, &pa, NULL, ytitle);
        api_svg_clip_begin(&s, &pa, "amplitude", NULL, NULL);
        for (size_t k = 0; k < o; k++) {
            api_style st = {api_color(API_FAMILY_SERIES, k), 1.8, NULL, NULL, 0};
            api_svg_polyline(&s, &pa, nf, f, a + k * nf, &st, 0);
            out_label(cJSON_GetArrayItem(outs, (int)k), lab, sizeof lab);
            api_legend_add(&lg, lab, &st, API_MARKER_NONE, NULL);
        }
        api_svg_group_end(&s);
        api_svg_axes(&s, &pp, "excitation frequency (Hz)", "phase (\xC2\xB0)");
        api_svg_clip_begin(&s, &pp, "phase", NULL, NULL);
        for (size_t k = 0; k < o; k++) {
            api_style st = {api_color(API_FAMILY_SERIES, k), 1.4, NULL, NULL, 0};
            /* split at the +-180 wrap so no vertical jump is drawn */
            size_t i0 = 0;
            for (size_t i = 1; i <= nf; i++)
                if (i == nf || fabs(b[k * nf + i] - b[k * nf + i - 1]) > 180) {
                    api_svg_polyline(&s, &pp, i - i0, f + i0, b + k * nf + i0, &st, 0);
                    i0 = i;
                }
        }
        api_svg_group_end(&s);
        api_svg_legend(&s, &lg, pa.x0 + pa.w + 12, pa.y0, 180, ph);
    }
    core_free(a);
    core_free(f);
    return api_svg_end(&s, svg, err);
}

core_code api_plot_frf(const api_plot_in *in, char **svg, core_err *err)
{
    return frf(in, 0, svg, err);
}

core_code api_plot_frf_nyquist(const api_plot_in *in, char **svg, core_err *err)
{
    return frf(in, 1, svg, err);
}

core_code api_csv_frf(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *fa = api_json_arr(res, "frequency_hz");
    const cJSON *outs = api_json_arr(res, "outputs");
    size_t nf = (size_t)cJSON_GetArraySize(fa), no = (size_t)cJSON_GetArraySize(outs);
    if (!fa || !outs || no == 0 || no > API_MAX_FRF_OUTPUTS)
        return api_plot_bad_result(err, "frequency_hz and outputs arrays");
    static const char *const keys[4] = {"re", "im", "amplitude", "phase_deg"};
    double *col[1 + 4 * API_MAX_FRF_OUTPUTS] = {NULL};
    core_code rc = CORE_OK;
    col[0] = api_json_numbers(fa, nf, err);
    size_t o = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, outs)
    {
        for (int q = 0; q < 4; q++)
            if (!(col[1 + 4 * o + (size_t)q] = out_numbers(e, keys[q], nf, err)))
                rc = CORE_E_NOMEM;
        o++;
    }
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "frequency_hz");
    cJSON_ArrayForEach(e, outs)
    {
        char lab[72];
        out_label(e, lab, sizeof lab);
        const char *u = api_json_str(e, "unit");
        for (int q = 0; q < 4; q++) {
            char h[160];
            snprintf(h, sizeof h, "%s %s%s%s%s", lab, keys[q], q < 3 ? " (" : "",
                     q < 3 ? (u ? u : "") : "", q < 3 ? ")" : "");
            api_buf_puts(&b, ",");
            api_buf_csv(&b, h);
        }
    }
    api_buf_puts(&b, "\r\n");
    for (size_t i = 0; rc == CORE_OK && i < nf; i++) {
        for (size_t c = 0; c < 1 + 4 * no; c++) {
            if (c)
                api_buf_puts(&b, ",");
            if (isfinite(col[c][i]))
                api_buf_exact(&b, col[c][i]);
        }
        api_buf_puts(&b, "\r\n");
    }
    for (size_t c = 0; c < 1 + 4 * no; c++)
        core_free(col[c]);
    if (rc != CORE_OK) {
        api_buf_fini(&b);
        return core_err_set(err, rc, "csv", "out of memory");
    }
    return api_buf_take(&b, csv, "csv", err);
}
