/* tests/api/test_design_report.c — the design report (api/design_report.c) of the disk unit of
 * tests/api/test_design.c: a self-contained HTML page whose tables are the analyses' results
 * (the modal table against a modal job run here), one id prefix per inline SVG, the separation
 * margins' verdict; a unit without a rated speed is refused at /rated_speed_rpm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/design_report.h"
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
