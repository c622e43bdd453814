/* tests/server/auth_client.c — see auth_client.h. */
#include "tests/server/auth_client.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

const char ta_unit_json[] =
    "{\"name\":\"auth unit\",\"materials\":{\"s\":{\"E\":2.06e11,\"nu\":0.29,\"rho\":7850}},"
    "\"shaft\":{\"sections\":[{\"length\":2.0,\"outer_diameter\":0.4,\"material\":\"s\","
    "\"elements\":2}]},\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[1e9,0],[0,1e9]],"
    "\"c\":[[0,0],[0,0]]},{\"name\":\"lower\",\"z\":2,\"k\":[[1e9,0],[0,1e9]],\"c\":"
    "[[0,0],[0,0]]}]}";
const char ta_modal_json[] = "{\"type\":\"modal\",\"speed_rpm\":0,\"modes\":2}";

int ta_request(unsigned port,
               const char *method,
               const char *path,
               const char *token,
               const char *extra,
               const char *json,
               tc_resp *out)
{
    size_t blen = json ? strlen(json) : 0, cap = 4096 + blen;
    char *raw = malloc(cap), auth[400] = "", body_head[128] = "";
    int n, rc;
    memset(out, 0, sizeof *out);
    if (!raw)
        return -1;
    if (token)
        snprintf(auth, sizeof auth, "Authorization: Bearer %s\r\n", token);
    if (json)
        snprintf(body_head, sizeof body_head,
                 "Content-Type: application/json\r\nContent-Length: %zu\r\n", blen);
    n = snprintf(raw, cap, "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n%s%s%s\r\n",
                 method, path, auth, body_head, extra ? extra : "");
    if (n < 0 || (size_t)n + blen >= cap) {
        free(raw);
        return -1;
    }
    if (json)
        memcpy(raw + n, json, blen);
    rc = tc_raw(port, raw, (size_t)n + blen, out);
    free(raw);
    return rc;
}

int ta_status(
    unsigned port, const char *method, const char *path, const char *token, const char *json)
{
    tc_resp r;
    int st = ta_request(port, method, path, token, NULL, json, &r) == 0 ? r.status : 0;
    tc_resp_fini(&r);
    return st;
}

int ta_token_create(const char *db,
                    const char *role,
                    const char *name,
                    const char *expires_days,
                    char *secret,
                    size_t size)
{
    const char *args[12] = {"token", "create", "--db", db, "--role", role, "--name", name, NULL};
    char *out = NULL, *last;
    size_t len = 0;
    int rc;
    if (expires_days) {
        args[8] = "--expires-days";
        args[9] = expires_days;
        args[10] = NULL;
    }
    rc = tc_run(args, &out, &len);
    secret[0] = '\0';
    if (out) {
        while (len > 0 && out[len - 1] == '\n')
            out[--len] = '\0';
        last = strrchr(out, '\n');
        snprintf(secret, size, "%s", last ? last + 1 : out);
    }
    free(out);
    return rc;
}

int ta_is_problem(const tc_resp *r, int status)
{
    char ct[96];
    cJSON *o = r->body ? cJSON_ParseWithLengthOpts(r->body, r->len, NULL, 0) : NULL;
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(o, "status");
    const cJSON *title = cJSON_GetObjectItemCaseSensitive(o, "title");
    int ok = r->status == status && tc_header(r, "Content-Type", ct, sizeof ct) &&
             strcmp(ct, "application/problem+json") == 0 && cJSON_IsNumber(st) &&
             st->valueint == status && cJSON_IsString(title);
    cJSON_Delete(o);
    return ok;
}
