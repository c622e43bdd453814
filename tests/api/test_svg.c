/* tests/api/test_svg.c — the SVG writer and its buffer (api/plot/svg.c, api/buf.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/buf.h"
#include "api/job.h"
#include "api/plot/svg.h"
#include "core/mem.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

/* Heckbert's example in "Nice numbers for graph labels" (Graphics Gems I): a range of
 * [0, 487] with about 5 ticks gets step 100 and loose bounds [0, 500]. */
T_TEST(svg_nice_ticks_heckbert)
{
    api_axis a;
    api_axis_nice(&a, 0, 487, 5);
    T_CHECK_REL(a.lo, 0, 0);
    T_CHECK_REL(a.hi, 500, 1e-12);
    T_CHECK_REL(a.step, 100, 1e-12);
    double t[16];
    size_t n = api_axis_ticks(&a, t, 16);
    T_CHECK_EQ(n, 6);
    for (size_t i = 0; i < n; i++)
        T_CHECK_REL(t[i], 100.0 * (double)i, 1e-12);
}

/* Steps are 1, 2 or 5 times a power of ten, bounds are multiples of the step that cover
 * the data, and ticks near zero are exactly zero. */
T_TEST(svg_nice_ticks_small_negative)
{
    api_axis a;
    api_axis_nice(&a, -0.0123, 0.0487, 7);
    double m = a.step / pow(10, floor(log10(a.step) + 1e-9));
    T_CHECK(fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9);
    T_CHECK(a.lo <= -0.0123 && a.hi >= 0.0487);
    T_CHECK_ABS(a.lo / a.step, round(a.lo / a.step), 1e-9);
    T_CHECK_ABS(a.hi / a.step, round(a.hi / a.step), 1e-9);
    double t[32];
    size_t n = api_axis_ticks(&a, t, 32);
    int has_zero = 0;
    for (size_t i = 0; i < n; i++)
        has_zero |= t[i] == 0.0 && !signbit(t[i]);
    T_CHECK(has_zero);
    char lab[32];
    api_axis_label(&a, 0.01, lab, sizeof lab);
    T_CHECK_STR(lab, "0.01");
}

/* Heckbert's loose step for [5, 250] is 100 ([0, 300]); the tighter 50 ([0, 250]) has at
 * most two more ticks, so it is taken. */
T_TEST(svg_nice_ticks_tighter_step)
{
    api_axis a;
    api_axis_nice(&a, 5, 250, 7);
    T_CHECK_REL(a.step, 50, 1e-12);
    T_CHECK_REL(a.hi, 250, 1e-12);
    T_CHECK_REL(a.lo, 0, 0);
}

T_TEST(svg_nice_degenerate_ranges)
{
    api_axis a;
    api_axis_nice(&a, 3.7, 3.7, 5);
    T_CHECK(a.lo < 3.7 && a.hi > 3.7);
    api_axis_nice(&a, 0, 0, 5);
    T_CHECK_REL(a.lo, 0, 0);
    T_CHECK_REL(a.hi, 1, 1e-12);
    api_axis_nice(&a, NAN, INFINITY, 5);
    T_CHECK_REL(a.lo, 0, 0);
    T_CHECK_REL(a.hi, 1, 1e-12);
    api_axis_nice(&a, 487, 0, 5); /* reversed input */
    T_CHECK_REL(a.hi, 500, 1e-12);
    T_CHECK_REL(api_nice_num(0.00631, 1), 0.005, 1e-12); /* 6.31 < 7 rounds to 5 */
    T_CHECK_REL(api_nice_num(0.00731, 1), 0.01, 1e-12);
    T_CHECK_REL(api_nice_num(0.00731, 0), 0.01, 1e-12);
    T_CHECK_REL(api_nice_num(2.385e6, 1), 2e6, 1e-12);
    T_CHECK_REL(api_nice_num(-1, 1), 0, 0);
    T_CHECK_REL(api_nice_num(NAN, 0), 0, 0);
}

T_TEST(svg_log_axis)
{
    api_axis a;
    api_axis_log(&a, 3.2e-6, 4.1e-3);
    T_CHECK_REL(a.lo, 1e-6, 1e-12);
    T_CHECK_REL(a.hi, 1e-2, 1e-12);
    double t[16];
    T_CHECK_EQ(api_axis_ticks(&a, t, 16), 5);
    api_axis_log(&a, 1e-12, 1e6); /* 18 decades: every 3rd labelled */
    T_CHECK(a.step >= 3);
    api_axis_log(&a, -1, 5); /* not positive: a sane default */
    T_CHECK_REL(a.lo, 1, 0);
    T_CHECK_REL(a.hi, 10, 1e-12);
}

T_TEST(svg_labels_and_prefixes)
{
    api_axis a;
    api_axis_nice(&a, 0, 2.385, 6);
    char lab[32];
    api_axis_label(&a, 1, lab, sizeof lab);
    T_CHECK_STR(lab, "1.0");
    api_axis_nice(&a, 0, 2.385e6, 6);
    api_axis_label(&a, 1.5e6, lab, sizeof lab);
    T_CHECK_STR(lab, "1.5e+06");
    double f;
    const char *p;
    api_si_prefix(7.545e-6, &f, &p);
    T_CHECK_REL(f, 1e6, 0);
    T_CHECK_STR(p, "\xC2\xB5");
    api_si_prefix(15500, &f, &p);
    T_CHECK_REL(f, 1e-3, 0);
    T_CHECK_STR(p, "k");
    api_si_prefix(0.385, &f, &p);
    T_CHECK_STR(p, "m");
    api_si_prefix(0, &f, &p);
    T_CHECK_STR(p, "");
}

T_TEST(svg_buf_escaping)
{
    api_buf b;
    api_buf_init(&b, 1024);
    api_buf_xml(&b, "<a&b>");
    api_buf_puts(&b, "|");
    api_buf_xml(&b, "\"q\" 'a'");
    api_buf_puts(&b, "|");
    api_buf_xml(&b, "bad\xFF\x01utf8 \xC3\xA5"); /* invalid byte, control char, valid U+00E5 */
    api_buf_puts(&b, "|");
    api_buf_xml(&b, "\xED\xA0\x80"); /* a UTF-16 surrogate encoded: invalid */
    api_buf_puts(&b, "|");
    api_buf_csv(&b, "a,\"b\"");
    api_buf_puts(&b, "|");
    api_buf_csv(&b, "plain");
    api_buf_puts(&b, "|");
    api_buf_exact(&b, 0.1);
    api_buf_puts(&b, "|");
    api_buf_num(&b, -0.0);
    char *s = NULL;
    T_CHECK_EQ(api_buf_take(&b, &s, "test", NULL), CORE_OK);
    T_CHECK_STR(s, "&lt;a&amp;b&gt;|&quot;q&quot; &apos;a&apos;|"
                   "bad\xEF\xBF\xBD\xEF\xBF\xBDutf8 \xC3\xA5|"
                   "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD|\"a,\"\"b\"\"\"|plain|0.1|0");
    api_free(s);
}

/* api_buf_exact round-trips every double (it is the CSV writer). */
T_TEST(svg_buf_exact_roundtrip)
{
    const double v[] = {
        1.0 / 3, 2.385e-17, 6.02214076e23, -0.7071067811865476, 5e-324, 1.7976931348623157e308};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        api_buf b;
        api_buf_init(&b, 64);
        api_buf_exact(&b, v[i]);
        char *s = NULL;
        T_CHECK_EQ(api_buf_take(&b, &s, "test", NULL), CORE_OK);
        T_CHECK(s && strtod(s, NULL) == v[i]);
        api_free(s);
    }
}

T_TEST(svg_buf_errors)
{
    /* The cap: 10 bytes fit, the 11th fails and the failure is sticky. */
    api_buf b;
    api_buf_init(&b, 10);
    api_buf_puts(&b, "0123456789");
    T_CHECK_EQ(b.code, CORE_OK);
    api_buf_puts(&b, "x");
    api_buf_puts(&b, "");
    core_err err;
    core_err_clear(&err);
    char *s = (char *)"not null";
    T_CHECK_EQ(api_buf_take(&b, &s, "svg", &err), CORE_E_LIMIT);
    T_CHECK(s == NULL);
    T_CHECK_EQ(err.code, CORE_E_LIMIT);
    T_CHECK_STR(err.where, "svg");
    /* A long printf beyond the small stack buffer, then the cap through printf. */
    api_buf_init(&b, 600);
    api_buf_printf(&b, "%0500d", 7);
    T_CHECK_EQ(b.len, 500);
    api_buf_printf(&b, "%0200d", 7);
    T_CHECK_EQ(api_buf_take(&b, &s, "svg", NULL), CORE_E_LIMIT);
    /* Non-finite numbers are an api bug, not silently written. */
    api_buf_init(&b, 100);
    api_buf_num(&b, NAN);
    T_CHECK_EQ(api_buf_take(&b, &s, "svg", NULL), CORE_E_INTERNAL);
    api_buf_init(&b, 100);
    api_buf_exact(&b, INFINITY);
    T_CHECK_EQ(api_buf_take(&b, &s, "svg", NULL), CORE_E_INTERNAL);
    /* Out of memory. */
    api_buf_init(&b, 100);
    core_fault_arm(1);
    api_buf_puts(&b, "abc");
    core_fault_arm(0);
    core_err_clear(&err);
    T_CHECK_EQ(api_buf_take(&b, &s, "csv", &err), CORE_E_NOMEM);
    T_CHECK_EQ(err.code, CORE_E_NOMEM);
    /* Nothing appended: an empty string, not NULL. */
    api_buf_init(&b, 100);
    T_CHECK_EQ(api_buf_take(&b, &s, "csv", NULL), CORE_OK);
    T_CHECK_STR(s, "");
    api_free(s);
    api_buf_fini(NULL);
}

/* A small plot: title with markup, axes, a polyline with a NaN in it, a legend. */
static char *draw_sample(const double *y, size_t n, core_code *rc)
{
    double x[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    api_svg s;
    api_svg_begin(&s, 800, 500, "T <a&b>", "sub");
    api_panel p = {.x0 = 80, .y0 = 60, .w = 500, .h = 380};
    api_axis_nice(&p.x, 0, 7, 6);
    api_axis_nice(&p.y, 0, 4.5, 6);
    api_svg_axes(&s, &p, "speed (rpm)", "amplitude (\xC2\xB5m)");
    api_svg_clip_begin(&s, &p, "mode", "mode", "1");
    api_style st = {"#1f77b4", 2, NULL, NULL, 0};
    api_svg_polyline(&s, &p, n, x, y, &st, 1);
    api_svg_group_end(&s);
    api_legend lg;
    api_legend_init(&lg);
    api_legend_add(&lg, "series <1>", &st, API_MARKER_CIRCLE, NULL);
    api_svg_legend(&s, &lg, 600, 60, api_legend_width(&lg, 100, 200), 380);
    char *out = NULL;
    *rc = api_svg_end(&s, &out, NULL);
    return out;
}

T_TEST(svg_document_structure)
{
    const double y[6] = {1, 2, 3, 2.5, 4, 3};
    core_code rc;
    char *svg = draw_sample(y, 6, &rc);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK(svg && strncmp(svg, "<?xml", 5) == 0);
    T_CHECK(strstr(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\"") != NULL);
    T_CHECK(strstr(svg, "viewBox=\"0 0 800 500\"") != NULL);
    T_CHECK(strstr(svg, "width=\"800\" height=\"500\"") != NULL);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK(strstr(svg, "T &lt;a&amp;b&gt;") != NULL);
    T_CHECK(strstr(svg, "<a&b>") == NULL);
    T_CHECK(strstr(svg, "series &lt;1&gt;") != NULL);
    T_CHECK_EQ(t_count(svg, "<polyline"), 1);
    T_CHECK_EQ(t_count(svg, "class=\"arrow\""), 1);
    T_CHECK(strstr(svg, "non-finite") == NULL);
    api_free(svg);
}

T_TEST(svg_nonfinite_points_dropped)
{
    /* NaN splits the line: [0,1] and [3..5] are polylines, the lone point 6 between the
     * infinity and the end is a dot. */
    const double y[8] = {1, 2, NAN, 3, 2.5, 4, INFINITY, 3};
    core_code rc;
    char *svg = draw_sample(y, 8, &rc);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_count(svg, "<polyline"), 2);
    T_CHECK(strstr(svg, "note: 2 non-finite points not drawn") != NULL);
    T_CHECK(strstr(svg, "nan") == NULL && strstr(svg, "inf") == NULL);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    api_free(svg);
}

T_TEST(svg_log_axis_drops_nonpositive)
{
    double x[4] = {1, 2, 3, 4}, y[4] = {1e-6, 0, 3e-5, -2};
    api_svg s;
    api_svg_begin(&s, 800, 500, NULL, NULL);
    api_panel p = {.x0 = 80, .y0 = 60, .w = 500, .h = 380};
    api_axis_nice(&p.x, 1, 4, 5);
    api_axis_log(&p.y, 1e-6, 3e-5);
    api_svg_axes(&s, &p, NULL, NULL);
    api_style st = {"#000000", 1, NULL, NULL, 0};
    T_CHECK_EQ(api_svg_polyline(&s, &p, 4, x, y, &st, 0), 2); /* two dots */
    T_CHECK_EQ(s.n_nonpos, 2);
    char *out = NULL;
    T_CHECK_EQ(api_svg_end(&s, &out, NULL), CORE_OK);
    T_CHECK(strstr(out, "2 non-positive points not drawn (log axis)") != NULL);
    T_CHECK(strstr(out, "<tspan") != NULL); /* 10 with a raised exponent */
    T_CHECK_EQ(t_svg_well_formed(out), 1);
    api_free(out);
}

T_TEST(svg_labels_do_not_overlap)
{
    api_svg s;
    api_svg_begin(&s, 800, 500, NULL, NULL);
    api_panel p = {.x0 = 80, .y0 = 60, .w = 500, .h = 380};
    p.x = (api_axis){0, 1, 0.2, 0, 0, 0};
    p.y = (api_axis){0, 1, 0.2, 0, 0, 0};
    int placed = 0;
    for (int i = 0; i < 4; i++)
        placed += api_svg_label(&s, &p, 300, 250, 10, "#000000", "123.4 rpm");
    T_CHECK_EQ(placed, 4);
    T_CHECK_EQ(s.n_boxes, 4);
    for (size_t i = 0; i < s.n_boxes; i++)
        for (size_t j = i + 1; j < s.n_boxes; j++) {
            const double *a = s.boxes[i], *b = s.boxes[j];
            T_CHECK(!(a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]));
        }
    /* Outside the panel nothing fits. */
    T_CHECK_EQ(api_svg_label(&s, &p, 2000, 2000, 10, "#000000", "x"), 0);
    api_svg_fini(&s);
}

T_TEST(svg_legend_overflow_and_fit)
{
    api_legend lg;
    api_legend_init(&lg);
    for (int i = 0; i < API_SVG_LEGEND_MAX + 6; i++)
        api_legend_add(&lg, "mode", NULL, API_MARKER_NONE, NULL);
    T_CHECK_EQ(lg.n, API_SVG_LEGEND_MAX);
    T_CHECK_EQ(lg.n_more, 6);
    api_svg s;
    api_svg_begin(&s, 800, 500, NULL, NULL);
    double h = api_svg_legend(&s, &lg, 600, 60, 150, 200); /* room for 11 rows */
    T_CHECK(h <= 200);
    char *out = NULL;
    T_CHECK_EQ(api_svg_end(&s, &out, NULL), CORE_OK);
    char more[32];
    snprintf(more, sizeof more, "+%d more", API_SVG_LEGEND_MAX + 6 - 10);
    T_CHECK(strstr(out, more) != NULL);
    api_free(out);

    char t[64] = "a rather long component name \xC3\xA5\xC3\xA5\xC3\xA5";
    api_svg_fit_text(t, 10, 60);
    T_CHECK(api_svg_text_width(t, 10) <= 60 + 1e-9);
    T_CHECK(strstr(t, "\xE2\x80\xA6") != NULL);
    char u[8] = "ab";
    api_svg_fit_text(u, 10, 100); /* fits: unchanged */
    T_CHECK_STR(u, "ab");
}

/* Every allocation of a document fails in turn: CORE_E_NOMEM each time, no leak (ASan). */
T_TEST(svg_oom_each_allocation)
{
    const double y[6] = {1, 2, 3, 2.5, 4, 3};
    int failures = 0;
    for (long n = 1; n < 100; n++) {
        core_fault_arm(n);
        core_code rc;
        char *svg = draw_sample(y, 6, &rc);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            api_free(svg);
            break;
        }
        failures++;
        T_CHECK_EQ(rc, CORE_E_NOMEM);
        T_CHECK(svg == NULL);
    }
    T_CHECK(failures >= 1);
}

/* Damping-ratio axes: round-off ratios of an undamped unit (±2.5e-13) give the plain
 * [0, 0.01] axis, not a ±1e-13 one; real data set the range; negative data are included. */
T_TEST(svg_damping_axis)
{
    api_axis a;
    api_axis_damping(&a, -2.5e-13, 2.3e-13);
    T_CHECK_REL(a.lo, 0, 0);
    T_CHECK(a.hi >= 0.01 && a.hi <= 0.02);
    api_axis_damping(&a, 0.0342, 0.2689);
    T_CHECK_REL(a.lo, 0, 0);
    T_CHECK(a.hi >= 0.2689 && a.hi <= 0.35);
    api_axis_damping(&a, -0.0173, 0.0521);
    T_CHECK(a.lo <= -0.0173 && a.lo > -0.05);
    T_CHECK(a.hi >= 0.0521);
}
