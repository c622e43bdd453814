/* tests/server/test_ross_http.c — ROSS rotor files through the real binary (issue 17):
 * POST /api/v1/units?from=ross stores the converted unit and replies with its warnings[]
 * (document "ross"), a bad ROSS file is a 422 naming the ROSS member, another ?from is a 400;
 * `hydrorotor import ross`, `export ross` and `report` on the command line. Binary: HYDROROTOR_BIN.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "tests/api/svg_check.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

T_TEST(ross_http_post_from_ross)
{
    size_t len = 0;
    char *ross = t_read_data("ross/two_disks_tapered.json", &len);
    tc_server s;
    T_CHECK(ross != NULL);
    if (!ross || tc_server_init(&s) != 0) {
        free(ross);
        return;
    }
    if (tc_server_start(&s, NULL) != 0) {
        t_fail(__FILE__, __LINE__, "tc_server_start", "cannot start %s", tc_bin());
        tc_server_cleanup(&s);
        free(ross);
        return;
    }
    tc_resp r;
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units?from=ross", ross, &r), 0);
    T_CHECK_EQ(r.status, 201);
    cJSON *doc = cJSON_Parse(r.body ? r.body : "");
    const cJSON *w = cJSON_GetObjectItem(doc, "warnings");
    int taper = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, w) taper |=
        strcmp(cJSON_GetObjectItem(e, "pointer")->valuestring, "/ShaftElement_ShaftElement 2") == 0;
    T_CHECK(taper);
    T_CHECK_EQ(
        cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "shaft"), "sections")), 9);
    cJSON_Delete(doc);
    tc_resp_fini(&r);
    /* a disk off the shaft: 422 at its ROSS member */
    const char *bad = "{\"ShaftElement_A\": {\"L\": 1, \"idl\": 0, \"odl\": 0.1, \"idr\": 0, "
                      "\"odr\": 0.1, \"material\": {\"E\": 2e11, \"G_s\": 8e10, \"rho\": 7800}, "
                      "\"n\": 0}, \"DiskElement_D\": {\"n\": 9, \"m\": 1, \"Id\": 0, \"Ip\": 0}}";
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units?from=ross", bad, &r), 0);
    T_CHECK_EQ(r.status, 422);
    T_CHECK(r.body && strstr(r.body, "/DiskElement_D/n") != NULL);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units?from=madyn", ross, &r), 0);
    T_CHECK_EQ(r.status, 400);
    tc_resp_fini(&r);
    tc_server_stop(&s);

    /* the command line, both ways */
    char path[400], upath[400], *out = NULL;
    size_t n = 0;
    snprintf(path, sizeof path, "%s/rotor.json", s.dir);
    snprintf(upath, sizeof upath, "%s/unit.json", s.dir);
    T_CHECK_EQ(tc_write_file(path, ross), 0);
    const char *imp[] = {"import", "ross", path, "-o", upath, NULL};
    T_CHECK_EQ(tc_run(imp, &out, &n), 0);
    free(out);
    out = NULL;
    const char *exp[] = {"export", "ross", upath, NULL};
    T_CHECK_EQ(tc_run(exp, &out, &n), 0);
    T_CHECK(out && strstr(out, "\"ShaftElement_ShaftElement 8\"") != NULL);
    T_CHECK(out && strstr(out, "\"DiskElement_Disk 1\"") != NULL);
    free(out);
    out = NULL;
    const char *report[] = {"report", upath, NULL}; /* the imported unit has a rated speed */
    T_CHECK_EQ(tc_run(report, &out, &n), 0);
    T_CHECK(out && strncmp(out, "<!DOCTYPE html>", 15) == 0);
    free(out);
    tc_server_cleanup(&s);
    free(ross);
}
