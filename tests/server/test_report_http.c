/* tests/server/test_report_http.c — GET /api/v1/units/{id}/report through the real binary
 * (issue 17): the first GET enqueues a design_report job (202, Location, Retry-After), the
 * worker renders it, the next GET is the HTML of the unit's current revision (its name, its
 * revision and the modal table); a PUT makes a new revision, whose report is a new job;
 * ?refresh=1 forces one, a unit without rated_speed_rpm is a 422. Binary: HYDROROTOR_BIN. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "server/cli.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

#define POLL_S 120 /* the ASan build renders the 45 MW report in a few seconds */

static char *example_unit(void)
{
    char path[1024], *text = NULL;
    size_t len = 0;
    snprintf(path, sizeof path, "%s/examples/kaplan_45mw.json", t_srcdir());
    return srv_cli_read_file(path, 1 << 20, &text, &len, NULL) == CORE_OK ? text : NULL;
}

static void nap_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* The job id of a Location "/api/v1/jobs/N", 0 when there is none. */
static long location_job(const tc_resp *r)
{
    char loc[128];
    long id = 0;
    if (!tc_header(r, "Location", loc, sizeof loc) || sscanf(loc, "/api/v1/jobs/%ld", &id) != 1)
        return 0;
    return id;
}

/* GET path until it is no longer 202 (the response left in *r); the 202s' job ids must all be
 * want_job. */
static void poll_report(unsigned port, const char *path, long want_job, tc_resp *r)
{
    for (int i = 0; i < POLL_S * 10; i++) {
        if (tc_get(port, path, r) != 0 || r->status != 202)
            return;
        T_CHECK_EQ(location_job(r), want_job);
        tc_resp_fini(r);
        nap_ms(100);
    }
}

/* GET path answers status, with text in its body (text NULL: anything). */
static void expect(unsigned port, const char *path, int status, const char *text)
{
    tc_resp r;
    T_CHECK_EQ(tc_get(port, path, &r), 0);
    T_CHECK_EQ(r.status, status);
    T_CHECK(!text || (r.body && strstr(r.body, text)));
    tc_resp_fini(&r);
}

/* POST json as a unit: its id (0 on failure), its name into name. */
static long post_unit(unsigned port, const char *json, char *name, size_t size)
{
    tc_resp r;
    T_CHECK_EQ(tc_json(port, "POST", "/api/v1/units", json, &r), 0);
    T_CHECK_EQ(r.status, 201);
    cJSON *doc = cJSON_Parse(r.body ? r.body : "");
    long id = (long)cJSON_GetNumberValue(cJSON_GetObjectItem(doc, "id"));
    const char *n = cJSON_GetStringValue(cJSON_GetObjectItem(doc, "name"));
    snprintf(name, size, "%s", n ? n : "?");
    cJSON_Delete(doc);
    tc_resp_fini(&r);
    return id;
}

T_TEST(report_http_get_enqueues_then_serves_the_revision)
{
    char *unit = example_unit(), path[96], hdr[160];
    tc_server s;
    tc_resp r;
    T_CHECK(unit != NULL);
    if (!unit || tc_server_init(&s) != 0) {
        free(unit);
        return;
    }
    const char *extra[] = {"--workers", "1", NULL};
    if (tc_server_start(&s, extra) != 0) {
        t_fail(__FILE__, __LINE__, "tc_server_start", "cannot start %s", tc_bin());
        tc_server_cleanup(&s);
        free(unit);
        return;
    }
    char uname[160];
    long id = post_unit(s.port, unit, uname, sizeof uname);
    snprintf(path, sizeof path, "/api/v1/units/%ld/report", id);

    /* first GET: a queued job, answered 202 with its Location and a polling hint */
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 202);
    long job1 = location_job(&r);
    T_CHECK(job1 > 0);
    T_CHECK(tc_header(&r, "Retry-After", hdr, sizeof hdr) != NULL);
    cJSON *doc = cJSON_Parse(r.body ? r.body : "");
    T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItem(doc, "type")), "design_report");
    T_CHECK_EQ((long)cJSON_GetNumberValue(cJSON_GetObjectItem(doc, "unit_revision")), 1);
    cJSON_Delete(doc);
    tc_resp_fini(&r);

    /* while it is queued or running, every GET finds the same job: no second one */
    poll_report(s.port, path, job1, &r);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strstr(hdr, "text/html"));
    T_CHECK(tc_header(&r, "Content-Security-Policy", hdr, sizeof hdr) &&
            strstr(hdr, "style-src 'unsafe-inline'") && !strstr(hdr, "script-src"));
    T_CHECK(r.body && strncmp(r.body, "<!DOCTYPE html>", 15) == 0);
    T_CHECK(r.body && strstr(r.body, uname) != NULL);
    char src[96];
    snprintf(src, sizeof src, "unit %ld revision 1 (hydrorotor ", id);
    T_CHECK(r.body && strstr(r.body, src) != NULL);
    T_CHECK(r.body && strstr(r.body, "<th>frequency (Hz)</th>") != NULL); /* the modal table */
    T_CHECK(r.body && !strstr(r.body, "<script"));                        /* self-contained */
    T_CHECK(r.body && !strstr(r.body, "src=\"http"));
    tc_resp_fini(&r);
    /* finished: served again without a new job */
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    char jobs[96];
    snprintf(jobs, sizeof jobs, "/api/v1/jobs?unit=%ld", id);
    T_CHECK_EQ(tc_get(s.port, jobs, &r), 0);
    doc = cJSON_Parse(r.body ? r.body : "");
    T_CHECK_EQ(cJSON_GetNumberValue(cJSON_GetObjectItem(doc, "total")), 1);
    cJSON_Delete(doc);
    tc_resp_fini(&r);

    /* a PUT makes revision 2: its report is a new job, and it names revision 2 */
    char upath[64];
    snprintf(upath, sizeof upath, "/api/v1/units/%ld", id);
    T_CHECK_EQ(tc_json(s.port, "PUT", upath, unit, &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 202);
    long job2 = location_job(&r);
    T_CHECK(job2 > job1);
    tc_resp_fini(&r);
    poll_report(s.port, path, job2, &r);
    T_CHECK_EQ(r.status, 200);
    snprintf(src, sizeof src, "unit %ld revision 2 (hydrorotor ", id);
    T_CHECK(r.body && strstr(r.body, src) != NULL);
    tc_resp_fini(&r);

    /* ?refresh=1 renders anew; other values and other arguments are 400 */
    char q[128];
    snprintf(q, sizeof q, "%s?refresh=1", path);
    T_CHECK_EQ(tc_get(s.port, q, &r), 0);
    T_CHECK_EQ(r.status, 202);
    T_CHECK(location_job(&r) > job2);
    tc_resp_fini(&r);
    snprintf(q, sizeof q, "%s?refresh=yes", path);
    expect(s.port, q, 400, "refresh must be 0 or 1");
    snprintf(q, sizeof q, "%s?revision=1", path);
    expect(s.port, q, 400, "unknown query argument");
    expect(s.port, "/api/v1/units/999999/report", 404, NULL);

    /* the report is built on the rated speed: a unit without one is refused up front */
    doc = cJSON_Parse(unit);
    cJSON_DeleteItemFromObject(doc, "rated_speed_rpm");
    cJSON_DeleteItemFromObject(doc, "runaway_speed_rpm");
    cJSON_DeleteItemFromObject(doc, "operating_speed_range_rpm");
    char *bare = cJSON_PrintUnformatted(doc);
    cJSON_Delete(doc);
    snprintf(q, sizeof q, "/api/v1/units/%ld/report", post_unit(s.port, bare, uname, sizeof uname));
    expect(s.port, q, 422, "\"/rated_speed_rpm\"");
    cJSON_free(bare);

    tc_server_stop(&s);
    tc_server_cleanup(&s);
    free(unit);
}
