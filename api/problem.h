/* api/problem.h — RFC 9457 problem documents in docs/API.md's shape (STYLE E6). */
#ifndef API_PROBLEM_H
#define API_PROBLEM_H

#include "api/report.h"
#include "core/err.h"

/* HTTP status of a code: SYNTAX 400; SCHEMA, INVALID, LIMIT 422; TOO_LARGE 413;
 * MEDIA_TYPE 415; NOT_FOUND 404; METHOD 405; CONFLICT 409; QUEUE_FULL 503; else 500. */
int api_http_status(core_code code);

/* Reason phrase of an HTTP status ("Unprocessable Content"), static storage. */
const char *api_status_title(int status);

/* {"type":"about:blank","title","status","detail","instance"?,"code","errors":[{pointer,
 * message}]} — detail one sentence (the first error's when detail is NULL), instance may be
 * NULL, rep may be NULL (no errors[]). Caller frees with api_free; NULL on OOM. */
char *api_problem_json(
    int status, core_code code, const char *detail, const char *instance, const api_report *rep);

#endif
