/* tests/server/auth_client.h — requests with a Bearer token and extra headers for the access
 * control and HTTP-convention tests (test_auth.c, test_http_conventions.c, test_tls.c), on
 * top of tests/server/http_client.h; and tokens made with the real CLI. */
#ifndef TESTS_SERVER_AUTH_CLIENT_H
#define TESTS_SERVER_AUTH_CLIENT_H

#include <stddef.h>

#include "tests/server/http_client.h"

/* A small valid unit (one shaft section on two stiff bearings) and a modal request on it. */
extern const char ta_unit_json[];
extern const char ta_modal_json[];

/* method path with Authorization: Bearer token (NULL = none), extra header lines (each
 * ending in \r\n; NULL = none) and a JSON body (NULL = none). 0 when a response was read. */
int ta_request(unsigned port,
               const char *method,
               const char *path,
               const char *token,
               const char *extra,
               const char *json,
               tc_resp *out);
/* Only the status of such a request (0 when none was read). */
int ta_status(
    unsigned port, const char *method, const char *path, const char *token, const char *json);
/* `hydrorotor token create --db db --role role --name name [extra...]`: the secret (the last
 * stdout line) into secret; the exit status. */
int ta_token_create(const char *db,
                    const char *role,
                    const char *name,
                    const char *expires_days,
                    char *secret,
                    size_t size);
/* 1 when r is a problem document of this status (Content-Type, status and title members). */
int ta_is_problem(const tc_resp *r, int status);

#endif
