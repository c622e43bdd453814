/* tests/api/test_chunk_blob.c — chunk portability (api_job_save_chunk / api_job_load_chunk,
 * api/chunk_blob.c): every chunk of a chunked analysis runs in its own freshly created job
 * (as on another worker process), is saved as a blob, and all blobs are loaded into yet
 * another fresh job, which finishes. The result text must be byte-equal to a one-chunk run of
 * the same request in one job — the independent computation — for 1, 3 and one chunk per work
 * item. Then the refusals: a blob of another analysis, chunk, chunk count, mesh, a truncated
 * or corrupted blob is CORE_E_INVALID with a detail naming it, and the job stays usable. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <sodium.h>

#include "api/job.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

static api_job *make(const char *unit, const char *req)
{
    api_report rep;
    api_job *job = NULL;
    core_code rc = api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL);
    if (rc != CORE_OK)
        t_fail(__FILE__, __LINE__, "api_job_create", "%s: %s", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
    return job;
}

static char *finish(api_job *job)
{
    char *out = NULL;
    core_err e;
    core_err_clear(&e);
    if (api_job_finish(job, &out, &e) != CORE_OK)
        t_fail(__FILE__, __LINE__, "api_job_finish", "%s: %s", e.where, e.detail);
    return out;
}

/* The reference: one job, one chunk. */
static char *one_chunk(const char *unit, const char *req)
{
    api_job *job = make(unit, req);
    core_err e;
    core_err_clear(&e);
    char *out = NULL;
    if (job && api_job_run_chunk(job, 0, 1, NULL, NULL, &e) == CORE_OK)
        out = finish(job);
    api_job_destroy(job);
    return out;
}

/* Chunk k of n in a job of its own, as a blob (*len bytes; free with api_free). */
static unsigned char *
save_one(const char *unit, const char *req, size_t k, size_t n_chunks, size_t *len)
{
    api_job *job = make(unit, req);
    unsigned char *blob = NULL;
    core_err e;
    core_err_clear(&e);
    if (job && api_job_run_chunk(job, k, n_chunks, NULL, NULL, &e) == CORE_OK)
        api_job_save_chunk(job, k, n_chunks, &blob, len, &e);
    if (!blob)
        t_fail(__FILE__, __LINE__, "save", "chunk %zu of %zu: %s: %s", k, n_chunks, e.where,
               e.detail);
    api_job_destroy(job);
    return blob;
}

/* Every chunk saved by its own job, loaded (last first) into a fresh one, finished. */
static char *portable(const char *unit, const char *req, size_t n_chunks)
{
    unsigned char **blobs = calloc(n_chunks, sizeof *blobs);
    size_t *lens = calloc(n_chunks, sizeof *lens);
    for (size_t k = 0; k < n_chunks; k++)
        blobs[k] = save_one(unit, req, k, n_chunks, &lens[k]);
    api_job *job = make(unit, req);
    int ok = job != NULL;
    T_CHECK(api_job_chunks_portable(job));
    for (size_t k = n_chunks; ok && k-- > 0;) {
        core_err e;
        core_err_clear(&e);
        if (api_job_load_chunk(job, k, n_chunks, blobs[k], lens[k], &e) != CORE_OK) {
            t_fail(__FILE__, __LINE__, "load", "chunk %zu of %zu: %s", k, n_chunks, e.detail);
            ok = 0;
        }
    }
    char *out = ok ? finish(job) : NULL;
    api_job_destroy(job);
    for (size_t k = 0; k < n_chunks; k++)
        api_free(blobs[k]);
    free(blobs);
    free(lens);
    return out;
}

static void same_text(const char *file, int line, const char *got, const char *want, size_t n)
{
    if (!got || !want) {
        t_fail(file, line, "result", "no result for %zu chunks", n);
        return;
    }
    size_t i = 0;
    while (got[i] && got[i] == want[i])
        i++;
    if (got[i] == want[i])
        t_pass();
    else
        t_fail(file, line, "byte-equal", "%zu chunks: results differ at byte %zu of %zu: ...%.40s",
               n, i, strlen(want), got + (i > 20 ? i - 20 : 0));
}

/* The request on the example unit, portable in 1, 3 and n_items chunks. */
static void check_splits(const char *unit_file, const char *req, size_t n_items)
{
    char *unit = t_read_file(unit_file, NULL);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    char *ref = one_chunk(unit, req);
    const size_t splits[3] = {1, 3, n_items};
    for (int i = 0; i < 3; i++) {
        char *got = portable(unit, req, splits[i]);
        same_text(__FILE__, __LINE__, got, ref, splits[i]);
        api_free(got);
    }
    api_free(ref);
    free(unit);
}

static char *read_request(const char *rel)
{
    char *req = t_read_file(rel, NULL);
    T_CHECK(req != NULL);
    return req;
}

T_TEST(chunk_blob_campbell_portable)
{
    char *req = read_request("examples/requests/kaplan_45mw_campbell.json");
    if (req)
        check_splits("examples/kaplan_45mw.json", req, 101);
    free(req);
}

T_TEST(chunk_blob_unbalance_portable)
{
    char *req = read_request("examples/requests/kaplan_45mw_unbalance.json");
    if (req)
        check_splits("examples/kaplan_45mw.json", req, 50);
    free(req);
}

/* ---- refusals ------------------------------------------------------------------------ */

/* A load that must fail with CORE_E_INVALID and a detail containing msg. */
static void refused_at(int line,
                       api_job *job,
                       size_t k,
                       size_t n,
                       const unsigned char *blob,
                       size_t len,
                       const char *msg)
{
    core_err e;
    core_err_clear(&e);
    core_code rc = api_job_load_chunk(job, k, n, blob, len, &e);
    if (rc == CORE_E_INVALID && strstr(e.detail, msg))
        t_pass();
    else
        t_fail(__FILE__, line, "refused", "code %d, detail \"%s\", expected \"%s\"", (int)rc,
               e.detail, msg);
}
#define refused(job, k, n, blob, len, msg) refused_at(__LINE__, job, k, n, blob, len, msg)

/* blob with its checksum recomputed after an edit of the payload (as a buggy writer would
 * seal it): the payload's own checks must catch it. */
static void reseal(unsigned char *blob, size_t len)
{
    crypto_generichash(blob + len - 32, 32, blob, len - 32, NULL, 0);
}

/* Another unit: the kaplan unit with its third shaft section in 6 elements instead of 5. */
static char *finer_mesh(const char *unit)
{
    cJSON *u = cJSON_Parse(unit);
    cJSON *sec =
        cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetObjectItem(u, "shaft"), "sections"), 2);
    cJSON_SetNumberValue(cJSON_GetObjectItem(sec, "elements"), 6);
    char *s = cJSON_PrintUnformatted(u);
    cJSON_Delete(u);
    return s;
}

T_TEST(chunk_blob_refusals)
{
    char *unit = t_read_file("examples/kaplan_45mw.json", NULL);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    const char *req = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 250, "
                      "\"steps\": 9}, \"modes\": 4, \"orders\": [1, 2]}";
    /* the same request written differently is the same request */
    const char *req2 = "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":250,\"steps\":9},"
                       "\"modes\":4,\"orders\":[1,2]}";
    const char *req_other = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 250, "
                            "\"steps\": 9}, \"modes\": 5, \"orders\": [1, 2]}";
    char *ref = one_chunk(unit, req);
    size_t len[3];
    unsigned char *b[3];
    for (size_t k = 0; k < 3; k++)
        b[k] = save_one(unit, req, k, 3, &len[k]);
    size_t len2;
    unsigned char *b_n2 = save_one(unit, req, 0, 2, &len2);
    char *fine = finer_mesh(unit);
    size_t len_fine;
    unsigned char *b_fine = save_one(fine, req, 0, 3, &len_fine);
    size_t len_other;
    unsigned char *b_other = save_one(unit, req_other, 0, 3, &len_other);
    size_t len_ub;
    unsigned char *b_ub = save_one(unit,
                                   "{\"type\": \"unbalance_response\", \"speed_rpm\": "
                                   "{\"from\": 5, \"to\": 250, \"steps\": 9}}",
                                   0, 3, &len_ub);
    if (!ref || !b[0] || !b[1] || !b[2] || !b_n2 || !b_fine || !b_other || !b_ub)
        goto out;

    api_job *job = make(unit, req2);
    if (!job)
        goto out;
    refused(job, 0, 3, b_ub, len_ub,
            "analysis is \"unbalance_response\" in the blob, \"campbell\" in this job");
    refused(job, 0, 3, b[1], len[1], "chunk k is 1 in the blob, 0 in this job");
    refused(job, 0, 3, b_n2, len2, "n_chunks is 2 in the blob, 3 in this job");
    refused(job, 0, 3, b_fine, len_fine, "n_dof (model size)");
    refused(job, 0, 3, b_other, len_other, "another unit or request");
    refused(job, 0, 3, b[0], len[0] - 1, "truncated");
    refused(job, 0, 3, b[0], 10, "too short");
    refused(job, 0, 3, NULL, 0, "too short");
    /* one byte flipped in the middle of the payload, then in the header's name */
    b[0][len[0] / 2] ^= 0x10;
    refused(job, 0, 3, b[0], len[0], "checksum mismatch");
    b[0][len[0] / 2] ^= 0x10;
    b[0][12] ^= 0x01;
    refused(job, 0, 3, b[0], len[0], "analysis is \"bampbell\" in the blob");
    b[0][12] ^= 0x01;
    /* a payload that passes the checksum but not the reader: the chunk's first speed index
     * (payload byte 0, after the 116-byte header), then the first speed's mode count */
    b[0][116] ^= 0x01;
    reseal(b[0], len[0]);
    refused(job, 0, 3, b[0], len[0], "the first speed index is 1 in the blob, 0 in this job");
    b[0][116] ^= 0x01;
    b[0][116 + 16 + 8 + 7] = 0x7f;
    reseal(b[0], len[0]);
    refused(job, 0, 3, b[0], len[0], "at most");
    b[0][116 + 16 + 8 + 7] = 0;
    reseal(b[0], len[0]);
    /* cut inside the payload: the header length and the bytes disagree */
    refused(job, 0, 3, b[0], len[0] - 40, "truncated");
    /* the job is unharmed: the right blobs give the one-chunk result */
    for (size_t k = 0; k < 3; k++) {
        core_err e;
        core_err_clear(&e);
        T_CHECK(api_job_load_chunk(job, k, 3, b[k], len[k], &e) == CORE_OK);
    }
    char *got = finish(job);
    same_text(__FILE__, __LINE__, got, ref, 3);
    api_free(got);
    api_job_destroy(job);
out:
    for (size_t k = 0; k < 3; k++)
        api_free(b[k]);
    api_free(b_n2);
    api_free(b_fine);
    api_free(b_other);
    api_free(b_ub);
    cJSON_free(fine);
    api_free(ref);
    free(unit);
}

/* Non-portable jobs say so, and save / load refuse them by name. */
T_TEST(chunk_blob_not_portable)
{
    char *unit = t_read_file("examples/kaplan_45mw.json", NULL);
    char *req = read_request("examples/requests/kaplan_45mw_modal.json");
    api_job *job = unit && req ? make(unit, req) : NULL;
    T_CHECK(job != NULL && !api_job_chunks_portable(job));
    if (job) {
        unsigned char *blob = NULL;
        size_t len = 0;
        core_err e;
        core_err_clear(&e);
        T_CHECK(api_job_run_chunk(job, 0, 1, NULL, NULL, &e) == CORE_OK);
        T_CHECK(api_job_save_chunk(job, 0, 1, &blob, &len, &e) == CORE_E_INVALID);
        T_CHECK(blob == NULL && strstr(e.detail, "modal") != NULL);
    }
    api_job_destroy(job);
    free(req);
    free(unit);
}
