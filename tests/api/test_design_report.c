/* tests/api/test_design_report.c — the design report (api/analysis/design/design_report.c) of the
 * disk unit of tests/api/test_design.c: a self-contained HTML page whose tables are the analyses'
 * results (the modal table against a modal job run here), one id prefix per inline SVG, the
 * separation margins' verdict; a unit without a rated speed is refused at /rated_speed_rpm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/design/design_report.h"
#include "api/job.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

static const char unit_json[] =
    "{\"name\": \"disk <&> unit\", \"rated_speed_rpm\": 600,"
    " \"operating_speed_range_rpm\": {\"min\": 500, \"max\": 650}, \"runaway_speed_rpm\": 1100,"
    " \"materials\": {\"steel\": {\"E\": 2e11, \"G\": 8e10, \"rho\": 7800}},"
    " \"shaft\": {\"sections\": [{\"length\": 1.6, \"outer_diameter\": 0.4, \"material\":"
    " \"steel\", \"elements\": 4}]},"
    " \"rigid_bodies\": [{\"name\": \"disk\", \"z\": 0.8, \"mass\": 2000, \"Jp\": 300,"
    "   \"Jt\": 900, \"unbalance\": {\"eccentricity\": 1e-4, \"phase_deg\": 0}}],"
    " \"bearings\": ["
    "   {\"name\": \"upper\", \"z\": 0, \"k\": [[2e8, 0], [0, 2e8]], \"c\": [[4e4, 0], [0, 4e4]]},"
    "   {\"name\": \"lower\", \"z\": 1.6, \"k\": [[2e8, 0], [0, 3e8]],"
    "    \"c\": [[4e4, 0], [0, 4e4]]}]}";

T_TEST(design_report_html)
{
    char *html = NULL;
    api_report rep;
    T_CHECK_EQ(api_design_report(unit_json, strlen(unit_json), "unit.json", &html, &rep), CORE_OK);
    if (!html)
        return;
    T_CHECK(strncmp(html, "<!DOCTYPE html>", 15) == 0);
    T_CHECK(strstr(html, "disk &lt;&amp;&gt; unit") != NULL); /* the name escaped */
    T_CHECK(strstr(html, "@media print") != NULL);
    T_CHECK(strstr(html, "<link") == NULL && strstr(html, "src=") == NULL); /* nothing external */
    T_CHECK_EQ(t_count(html, "<svg"), 4);
    const char *ids[4] = {"id=\"m1-c0\"", "id=\"pc-c0\"", "id=\"ucs-c0\"", "id=\"bf-c0\""};
    for (int i = 0; i < 4; i++)
        T_CHECK_EQ(t_count(html, ids[i]), 1);
    T_CHECK_EQ(t_count(html, "id=\"c"), 0); /* no unprefixed clip path */
    T_CHECK_EQ(t_count(html, "url(#c"), 0);
    T_CHECK(strstr(html, "Verdict: <strong class=\"") != NULL);
    /* the modal table holds the modal result at the rated speed, to the printed digits */
    char *out =
        t_job_run(unit_json, "{\"type\":\"modal\",\"speed_rpm\":600,\"modes\":8}", 1, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *m;
    int i = 0;
    cJSON_ArrayForEach(m, cJSON_GetObjectItem(doc, "modes"))
    {
        char row[96];
        snprintf(row, sizeof row, "<tr><td>%d</td><td>%.3f</td>", ++i,
                 cJSON_GetObjectItem(m, "freq_hz")->valuedouble);
        T_CHECK(strstr(html, row) != NULL);
    }
    T_CHECK(i > 0);
    cJSON_Delete(doc);
    api_free(out);
    api_free(html);

    /* no rated speed: refused */
    char *u = malloc(sizeof unit_json);
    if (!u)
        return;
    strcpy(u, unit_json);
    char *r = strstr(u, "\"rated_speed_rpm\": 600,");
    memset(r, ' ', strlen("\"rated_speed_rpm\": 600,"));
    T_CHECK(api_design_report(u, strlen(u), "x", &html, &rep) != CORE_OK);
    T_CHECK(html == NULL);
    T_CHECK(rep.n > 0 && strcmp(rep.errors[0].where, "/rated_speed_rpm") == 0);
    free(u);
}

/* A rigid rotor (the 1 m shaft is ~1500 x stiffer than its bearings) on two equal bearings k
 * at z = 0 and L, a point magnetic pull kR at midspan with stator eccentricity e, a lateral
 * turbine force F at z = L. Statics of the rigid body: the translation at midspan
 * u = (kR e + F) / (2k - kR), the tilt theta = F / (k L), so the runner (z = L) sits at
 * u + F / (2k). With k = 2e7 N/m, kR = 1e7 N/m, e = 1 mm, F = 20 kN: u = 1 mm (10 % of the
 * 10 mm air gap), air-gap eccentricity (u + e) / dR = 20 %, pull kR (u + e) = 20 kN, runner
 * offset 1.5 mm. The shaft's own flexibility moves these by < 0.1 %. */
static const char pull_unit[] =
    "{\"name\": \"pull and rub\", \"rated_speed_rpm\": 300,"
    " \"materials\": {\"steel\": {\"E\": 2e11, \"G\": 8e10, \"rho\": 7800}},"
    " \"shaft\": {\"sections\": [{\"length\": 1.6, \"outer_diameter\": 1.0, \"material\":"
    " \"steel\", \"elements\": 4}]},"
    " \"rigid_bodies\": [{\"name\": \"rotor\", \"z\": 0.8, \"mass\": 2000, \"Jp\": 300,"
    "   \"Jt\": 900, \"unbalance\": {\"eccentricity\": 1e-5, \"phase_deg\": 0}}],"
    " \"bearings\": ["
    "   {\"name\": \"upper\", \"z\": 0, \"k\": [[2e7, 0], [0, 2e7]], \"c\": [[4e5, 0], [0, 4e5]]},"
    "   {\"name\": \"lower\", \"z\": 1.6, \"k\": [[2e7, 0], [0, 2e7]],"
    "    \"c\": [[4e5, 0], [0, 4e5]]}],"
    " \"generator\": {\"hub_z\": 0.8, \"rim_height\": 0, \"rim_offset\": 0, \"air_gap\": 0.01,"
    "   \"magnetic_pull\": {\"model\": \"linear\", \"k_radial\": 1e7, \"k_tangential\": 0},"
    "   \"stator_eccentricity\": {\"x\": 1e-3, \"y\": 0}},"
    " \"turbine\": {\"z\": 1.6, \"radius\": 1, \"clearance\": CLEARANCE, \"contact_stiffness\": "
    "1e10,"
    "   \"friction\": 0.1, \"lateral_force\": {\"x\": 2e4, \"y\": 0}}}";

/* The number that follows "<th>label</th><td>" in html (NAN when absent). */
static double cell(const char *html, const char *label)
{
    char key[160];
    snprintf(key, sizeof key, "<th>%s</th><td>", label);
    const char *p = strstr(html, key);
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

/* The report of pull_unit with the turbine clearance text (mm) put in. */
static char *pull_report(const char *clearance)
{
    char u[sizeof pull_unit + 32], *html = NULL;
    const char *at = strstr(pull_unit, "CLEARANCE");
    snprintf(u, sizeof u, "%.*s%s%s", (int)(at - pull_unit), pull_unit, clearance,
             at + strlen("CLEARANCE"));
    api_report rep;
    T_CHECK_EQ(api_design_report(u, strlen(u), "pull.json", &html, &rep), CORE_OK);
    return html;
}

T_TEST(design_report_pull_and_rub_closed_form)
{
    char *html = pull_report("0.002");
    if (!html)
        return;
    T_CHECK(strstr(html, "<h2>Magnetic pull: stationary point and its stability</h2>") != NULL);
    T_CHECK(strstr(html, "stable</th><td>yes") != NULL);
    T_CHECK_ABS(cell(html, "hub offset"), 1.0, 2e-3); /* mm */
    T_CHECK_ABS(cell(html, "air-gap eccentricity, hub / rim top / rim bottom"), 20.0, 0.05); /* % */
    T_CHECK_ABS(cell(html, "magnetic pull on the rotor"), 20.0, 0.05); /* kN */
    T_CHECK_ABS(cell(html, "static offset at the runner"), 1.5, 3e-3); /* mm */
    T_CHECK_ABS(cell(html, "runner clearance"), 2.0, 1e-12);
    /* the sum is offset + the largest orbit, the margin clearance - sum, as printed (4 digits) */
    double sum = cell(html, "static offset + largest orbit"), orbit = NAN;
    const char *o = strstr(html, "; largest ");
    if (o)
        orbit = strtod(o + strlen("; largest "), NULL);
    T_CHECK(orbit > 0 && orbit < 0.1); /* 10 um of unbalance on a stiff rotor */
    T_CHECK_ABS(sum, cell(html, "static offset at the runner") + orbit, 2e-3);
    T_CHECK_ABS(cell(html, "margin to the clearance"), 2.0 - sum, 2e-3);
    T_CHECK(strstr(html, "class=\"pass\">pass</strong> (static offset") != NULL);
    T_CHECK(strstr(html, "class=\"pass\">pass</strong> (a stationary point") != NULL);
    api_free(html);
    /* a clearance below the offset: the rub check fails, the pull verdict does not change */
    html = pull_report("0.0012");
    if (!html)
        return;
    T_CHECK(strstr(html, "class=\"fail\">fail</strong> (static offset") != NULL);
    T_CHECK(strstr(html, "class=\"pass\">pass</strong> (a stationary point") != NULL);
    T_CHECK(cell(html, "margin to the clearance") < 0);
    api_free(html);
}
