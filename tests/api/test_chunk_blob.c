/* tests/api/test_chunk_blob.c — chunk portability (api_job_save_chunk / api_job_load_chunk,
 * api/chunk_blob.c): every chunk of a chunked analysis runs in its own freshly created job
 * (as on another worker process), is saved as a blob, and all blobs are loaded into yet
 * another fresh job, which finishes. The result text must be byte-equal to a one-chunk run of
 * the same request in one job — the independent computation — for 1, 3 and one chunk per work
 * item. Then the refusals: a blob of another analysis, chunk, chunk count, mesh, a truncated
 * or corrupted blob is CORE_E_INVALID with a detail naming it, and the job stays usable. */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <sodium.h>

#include "api/analysis.h"
#include "api/job.h"
#include "core/mem.h"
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

/* The reference: one job runs all n_chunks chunks, one after another (1: the one-chunk run). */
static char *in_process(const char *unit, const char *req, size_t n_chunks)
{
    api_job *job = make(unit, req);
    core_err e;
    core_err_clear(&e);
    int ok = job != NULL;
    for (size_t k = 0; ok && k < n_chunks; k++)
        ok = api_job_run_chunk(job, k, n_chunks, NULL, NULL, &e) == CORE_OK;
    char *out = ok ? finish(job) : NULL;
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

/* The request on the example unit, portable in 1, 3 and n_items chunks: byte-equal to a
 * one-chunk run — or, for a bifurcation with parallel segments (split_free 0), whose segments
 * start afresh and so depend on the split by design, to one process running the same split. */
static void
check_splits_at(int line, const char *unit_file, const char *req, size_t n_items, int split_free)
{
    char *unit = t_read_file(unit_file, NULL);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    char *ref = in_process(unit, req, 1);
    const size_t splits[3] = {1, 3, n_items};
    for (int i = 0; i < 3; i++) {
        char *got = portable(unit, req, splits[i]);
        char *want = split_free ? NULL : in_process(unit, req, splits[i]);
        same_text(__FILE__, line, got, want ? want : ref, splits[i]);
        api_free(want);
        api_free(got);
    }
    api_free(ref);
    free(unit);
}
#define check_splits(unit_file, req, n_items) check_splits_at(__LINE__, unit_file, req, n_items, 1)

static char *read_request(const char *rel)
{
    char *req = t_read_file(rel, NULL);
    T_CHECK(req != NULL);
    return req;
}

/* The example request examples/requests/kaplan_45mw_<what>.json of n_items work items. */
static void check_example(const char *what, size_t n_items)
{
    char rel[96];
    snprintf(rel, sizeof rel, "examples/requests/kaplan_45mw_%s.json", what);
    char *req = read_request(rel);
    if (req)
        check_splits("examples/kaplan_45mw.json", req, n_items);
    free(req);
}

T_TEST(chunk_blob_campbell_portable)
{
    check_example("campbell", 101);
}

T_TEST(chunk_blob_unbalance_portable)
{
    check_example("unbalance", 50);
}

T_TEST(chunk_blob_ucs_portable)
{
    check_example("ucs", 61);
}

/* One chunk per geometry bearing (three on this unit, each warm-started along its own
 * speeds); with static-load bearings (coupled: one chunk does all) the later chunks are empty. */
T_TEST(chunk_blob_bearing_coefficients_portable)
{
    char *req = read_request("examples/requests/kaplan_45mw_computed_bearings_coefficients.json");
    if (req)
        check_splits("examples/kaplan_45mw_computed_bearings.json", req, 3);
    free(req);
    check_splits("examples/kaplan_45mw_static_loads.json",
                 "{\"type\": \"bearing_coefficients\", \"speed_rpm\": {\"from\": 50, \"to\": "
                 "150, \"steps\": 3}}",
                 2);
}

T_TEST(chunk_blob_frf_portable)
{
    check_example("frf", 400);
}

/* A static sweep over the rim offset (4 of its 7 points have no stationary point), and a modal
 * sweep on a 5 x 3 grid, chunked by rows, whose hub_z = 99 row is invalid: the reasons travel
 * in the blob. */
T_TEST(chunk_blob_sweep_portable)
{
    check_splits(
        "examples/generator_70mw_d_5pct.json",
        "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/rim_offset\", "
        "\"from\": -0.9, \"to\": 0.9, \"steps\": 7}], \"analysis\": {\"type\": \"static\", "
        "\"speed_rpm\": 125, \"modes\": 4}}",
        7);
    check_splits(
        "examples/generator_74mva.json",
        "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
        "\"/generator/magnetic_pull/k_radial\", \"from\": 0, \"to\": 2.0e8, \"steps\": 5}, "
        "{\"pointer\": \"/generator/hub_z\", \"values\": [1, 2, 99]}], "
        "\"analysis\": {\"type\": \"modal\", \"speed_rpm\": 257, \"modes\": 4}}",
        3);
}

T_TEST(chunk_blob_reduction_portable)
{
    check_example("reduction", 21);
}

/* The example's bifurcation, shortened (7 speeds, 30 + 20 revolutions) and in parallel
 * segments. */
T_TEST(chunk_blob_bifurcation_portable)
{
    check_splits_at(__LINE__, "examples/kaplan_45mw.json",
                    "{ \"type\": \"bifurcation\", \"speed_rpm\": { \"from\": 300, \"to\": 500, "
                    "\"steps\": 7 }, \"transient_revolutions\": 30, \"sections\": 20, "
                    "\"initial\": \"static\", \"model\": \"reduced\", \"reduction\": { "
                    "\"method\": \"iterated_irs\", \"iterations\": 5, \"masters\": { "
                    "\"nodes\": [1, 8] } }, \"parallel_segments\": true }",
                    7, 0);
}

/* The three blobs b (len bytes) load into job, which then finishes to ref. */
static void
loads_give(int line, api_job *job, unsigned char *const b[3], const size_t len[3], const char *ref)
{
    int ok = 1;
    for (size_t k = 0; k < 3; k++) {
        core_err e;
        core_err_clear(&e);
        ok &= api_job_load_chunk(job, k, 3, b[k], len[k], &e) == CORE_OK;
    }
    T_CHECK(ok);
    char *got = finish(job);
    same_text(__FILE__, line, got, ref, 3);
    api_free(got);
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
    char *ref = in_process(unit, req, 1);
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
    loads_give(__LINE__, job, b, len, ref);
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

/* Every chunked row is portable (the server may send its chunks to any worker), and only
 * chunked rows: a one-chunk analysis has nothing to move. */
T_TEST(chunk_blob_every_chunked_row_portable)
{
    size_t n_chunked = 0;
    for (size_t i = 0; i < api_analysis_count(); i++) {
        const api_analysis_row *row = api_analysis_at(i);
        int chunked = (row->flags & API_AN_CHUNKED) != 0;
        int portable = row->ops->save_chunk && row->ops->load_chunk;
        if (chunked == portable)
            t_pass();
        else
            t_fail(__FILE__, __LINE__, "portable", "%s: chunked %d, portable %d", row->name,
                   chunked, portable);
        n_chunked += chunked;
    }
    T_CHECK_EQ(n_chunked, 8u); /* campbell, unbalance_response, reduction, bifurcation, sweep,
                                  ucs, frf, bearing_coefficients */
}

typedef struct loader {
    api_job *job;
    size_t k, n;
    const unsigned char *blob;
    size_t len;
    core_code rc;
} loader;

static void *load_thread(void *p)
{
    loader *l = p;
    core_err e;
    core_err_clear(&e);
    l->rc = api_job_load_chunk(l->job, l->k, l->n, l->blob, l->len, &e);
    return NULL;
}

/* Loads of different chunks run concurrently on one job (as a merging worker may; make tsan
 * runs it). */
T_TEST(chunk_blob_tsan_concurrent_loads)
{
    char *unit = t_read_file("examples/kaplan_45mw.json", NULL);
    char *req = read_request("examples/requests/kaplan_45mw_campbell.json");
    enum { N = 4 };
    unsigned char *b[N] = {NULL};
    size_t len[N] = {0};
    char *ref = unit && req ? in_process(unit, req, 1) : NULL;
    for (size_t k = 0; ref && k < N; k++)
        b[k] = save_one(unit, req, k, N, &len[k]);
    api_job *job = ref ? make(unit, req) : NULL;
    if (job && b[0] && b[1] && b[2] && b[3]) {
        loader l[N];
        pthread_t th[N];
        for (size_t k = 0; k < N; k++) {
            l[k] = (loader){job, k, N, b[k], len[k], CORE_E_INTERNAL};
            T_CHECK(pthread_create(&th[k], NULL, load_thread, &l[k]) == 0);
        }
        for (size_t k = 0; k < N; k++) {
            pthread_join(th[k], NULL);
            T_CHECK_EQ(l[k].rc, CORE_OK);
        }
        char *got = finish(job);
        same_text(__FILE__, __LINE__, got, ref, N);
        api_free(got);
    }
    api_job_destroy(job);
    for (size_t k = 0; k < N; k++)
        api_free(b[k]);
    api_free(ref);
    free(req);
    free(unit);
}

/* ---- damaged payloads and out of memory ---------------------------------------------- */

#define HEADER 116 /* api/chunk_blob.h: the fixed header before the payload */

/* blob's header with payload p (m bytes) and a valid checksum, as a writer with a bug (or a
 * reader of another version) would produce it: only the payload's own checks stand. */
static unsigned char *
reseal_payload(const unsigned char *blob, const unsigned char *p, size_t m, size_t *len)
{
    *len = HEADER + m + 32;
    unsigned char *b = malloc(*len);
    memcpy(b, blob, HEADER);
    memcpy(b + HEADER, p, m);
    for (int i = 0; i < 8; i++)
        b[HEADER - 8 + i] = (unsigned char)((uint64_t)m >> (8 * i));
    reseal(b, *len);
    return b;
}

/* For chunk 1 of 3 of the request: every payload cut short (in steps of `stride` bytes) is
 * refused with CORE_E_INVALID; payloads with bytes overwritten at pseudo-random places either
 * load or are refused, never anything else (ASan: no read out of bounds, no leak); after all
 * of it the right blobs still give the result of one process running the 3 chunks. */
static void damaged_at(int line, const char *unit, const char *req, size_t stride)
{
    char *ref = in_process(unit, req, 3);
    size_t len[3];
    unsigned char *b[3];
    for (size_t k = 0; k < 3; k++)
        b[k] = save_one(unit, req, k, 3, &len[k]);
    api_job *job = make(unit, req);
    if (!ref || !job || !b[0] || !b[1] || !b[2])
        goto out;
    size_t m = len[1] - HEADER - 32, n_cut = 0, n_ok = 0, n_bad = 0;
    for (size_t cut = 0; cut < m; cut += stride) {
        size_t l;
        unsigned char *d = reseal_payload(b[1], b[1] + HEADER, cut, &l);
        core_err e;
        core_err_clear(&e);
        n_cut += api_job_load_chunk(job, 1, 3, d, l, &e) == CORE_E_INVALID;
        free(d);
    }
    if (n_cut == (m + stride - 1) / stride)
        t_pass();
    else
        t_fail(__FILE__, line, "cut", "%zu of %zu cut payloads refused", n_cut,
               (m + stride - 1) / stride);
    unsigned char *p = malloc(m);
    uint64_t x = 88172645463325252u; /* xorshift64: the same damage on every run */
    for (int t = 0; t < 200; t++) {
        memcpy(p, b[1] + HEADER, m);
        for (int j = 0; j < 1 + t % 3; j++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            /* counts and indices live in the first bytes of an item: aim there half the time */
            size_t at = t % 2 ? (size_t)(x % m) : (size_t)(x % (m < 64 ? m : 64));
            p[at] = (unsigned char)(x >> 56);
        }
        size_t l;
        unsigned char *d = reseal_payload(b[1], p, m, &l);
        core_err e;
        core_err_clear(&e);
        core_code rc = api_job_load_chunk(job, 1, 3, d, l, &e);
        n_ok += rc == CORE_OK;
        n_bad += rc == CORE_E_INVALID;
        free(d);
    }
    free(p);
    if (n_ok + n_bad == 200 && n_bad > 0)
        t_pass();
    else
        t_fail(__FILE__, line, "damaged", "%zu loaded, %zu refused of 200", n_ok, n_bad);
    loads_give(line, job, b, len, ref);
out:
    api_job_destroy(job);
    for (size_t k = 0; k < 3; k++)
        api_free(b[k]);
    api_free(ref);
}

/* Chunk 0 of 2 saved and loaded with the n-th allocation failing, n = 1, 2, ...: CORE_E_NOMEM
 * every time (nothing leaks), and the job then takes the right blobs and finishes to the
 * result of one process running the 2 chunks. */
static void oom_at(int line, const char *unit, const char *req)
{
    char *ref = in_process(unit, req, 2);
    size_t len1;
    unsigned char *b1 = save_one(unit, req, 1, 2, &len1);
    api_job *a = make(unit, req);
    core_err e;
    core_err_clear(&e);
    if (!ref || !b1 || !a || api_job_run_chunk(a, 0, 2, NULL, NULL, &e) != CORE_OK)
        goto out;
    int done = 0;
    for (long n = 1; n < 100 && !done; n++) {
        api_job *job = make(unit, req);
        if (!job)
            break;
        unsigned char *b0 = NULL;
        size_t len0 = 0;
        core_err_clear(&e);
        core_fault_arm(n);
        core_code rc = api_job_save_chunk(a, 0, 2, &b0, &len0, &e);
        if (rc == CORE_OK)
            rc = api_job_load_chunk(job, 0, 2, b0, len0, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit && rc != CORE_E_NOMEM)
            t_fail(__FILE__, line, "oom", "allocation %ld failed: code %d (%s)", n, (int)rc,
                   e.detail);
        api_free(b0);
        b0 = save_one(unit, req, 0, 2, &len0);
        core_err_clear(&e);
        int ok = b0 && api_job_load_chunk(job, 0, 2, b0, len0, &e) == CORE_OK &&
                 api_job_load_chunk(job, 1, 2, b1, len1, &e) == CORE_OK;
        char *got = ok ? finish(job) : NULL;
        same_text(__FILE__, line, got, ref, 2);
        api_free(got);
        api_free(b0);
        api_job_destroy(job);
        done = !hit;
    }
    if (done)
        t_pass();
    else
        t_fail(__FILE__, line, "oom", "still allocating after 99 faults");
out:
    api_job_destroy(a);
    api_free(b1);
    api_free(ref);
}

static const char small_campbell[] =
    "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": "
    "250, \"steps\": 6}, \"modes\": 2, \"orders\": [1]}";
static const char small_bifurcation[] =
    "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 300, \"to\": 500, \"steps\": 4}, "
    "\"transient_revolutions\": 10, \"sections\": 8, \"initial\": \"static\", \"model\": "
    "\"reduced\", \"reduction\": {\"method\": \"guyan\", \"masters\": {\"nodes\": [1, 8]}}}";
static const char small_sweep[] =
    "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"values\": [1, 2, "
    "99, 2.5]}], \"analysis\": {\"type\": \"modal\", \"speed_rpm\": 257, \"modes\": 4}}";

T_TEST(chunk_blob_damaged_payloads)
{
    char *kaplan = t_read_file("examples/kaplan_45mw.json", NULL);
    char *gen = t_read_file("examples/generator_74mva.json", NULL);
    T_CHECK(kaplan && gen);
    if (kaplan && gen) {
        damaged_at(__LINE__, kaplan, small_campbell, 97);
        damaged_at(__LINE__, kaplan, small_bifurcation, 5);
        damaged_at(__LINE__, gen, small_sweep, 3);
        damaged_at(__LINE__, kaplan,
                   "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 500, "
                   "\"steps\": 5}, \"method\": \"guyan\", \"masters\": {\"nodes\": [1, 8]}, "
                   "\"modes\": 3}",
                   3);
    }
    free(gen);
    free(kaplan);
}

T_TEST(chunk_blob_out_of_memory)
{
    char *kaplan = t_read_file("examples/kaplan_45mw.json", NULL);
    char *gen = t_read_file("examples/generator_74mva.json", NULL);
    T_CHECK(kaplan && gen);
    if (kaplan && gen) {
        oom_at(__LINE__, kaplan, small_campbell);
        oom_at(__LINE__, kaplan, small_bifurcation);
        oom_at(__LINE__, gen, small_sweep);
        oom_at(__LINE__, kaplan,
               "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 5, \"to\": 250, "
               "\"steps\": 4}}");
    }
    free(gen);
    free(kaplan);
}

/* A chunk that has not run is not saved (no worker ships empty results as a chunk's): the
 * analyses that keep per-item done flags refuse by name. */
T_TEST(chunk_blob_save_before_run_refused)
{
    char *kaplan = t_read_file("examples/kaplan_45mw.json", NULL);
    char *gen = t_read_file("examples/generator_74mva.json", NULL);
    const char *reduction = "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 500, "
                            "\"steps\": 5}, \"method\": \"guyan\", \"masters\": {\"nodes\": [1, "
                            "8]}, \"modes\": 3}";
    char *brg = t_read_file("examples/kaplan_45mw_computed_bearings.json", NULL);
    const char *cases[6][2] = {
        {kaplan, small_campbell},
        {kaplan, small_bifurcation},
        {gen, small_sweep},
        {kaplan, reduction},
        {brg, "{\"type\": \"bearing_coefficients\", \"speed_rpm\": 100}"},
        {kaplan, "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 5, \"to\": 250, "
                 "\"steps\": 4}}"}};
    for (int c = 0; kaplan && gen && brg && c < 6; c++) {
        api_job *job = make(cases[c][0], cases[c][1]);
        unsigned char *blob = NULL;
        size_t len = 0;
        core_err e;
        core_err_clear(&e);
        core_code rc = job ? api_job_save_chunk(job, 1, 2, &blob, &len, &e) : CORE_E_INTERNAL;
        T_CHECK(rc == CORE_E_INVALID && blob == NULL && strstr(e.detail, "chunk 1 has not run"));
        api_job_destroy(job);
    }
    free(brg);
    free(gen);
    free(kaplan);
}

/* An unbalance response finishes only when every speed ran or was loaded: a job whose chunk 1
 * of 2 never ran fails naming the first missing speed instead of reporting zero responses. */
T_TEST(chunk_blob_unbalance_finish_refuses_gap)
{
    char *kaplan = t_read_file("examples/kaplan_45mw.json", NULL);
    api_job *job = kaplan ? make(kaplan, "{\"type\": \"unbalance_response\", \"speed_rpm\": "
                                         "{\"from\": 5, \"to\": 250, \"steps\": 4}}")
                          : NULL;
    T_CHECK(job != NULL);
    if (job) {
        core_err e;
        core_err_clear(&e);
        char *res = NULL;
        T_CHECK_EQ(api_job_run_chunk(job, 0, 2, NULL, NULL, &e), CORE_OK);
        T_CHECK_EQ(api_job_finish(job, &res, &e), CORE_E_INTERNAL);
        T_CHECK(res == NULL && strstr(e.detail, "speed 2 of 4 has not run") != NULL);
        api_free(res);
    }
    api_job_destroy(job);
    free(kaplan);
}
