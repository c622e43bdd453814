/* api/chunk_blob.h — one chunk's results as a self-describing byte string, so that a chunk can
 * run in one process and be merged in another (api_job_save_chunk / api_job_load_chunk,
 * api/job.h; api/README.md "Chunk portability").
 *
 * A blob is a fixed header, the analysis' payload and a checksum:
 *   "HRCHUNK\0" | u32 version | name[32] (NUL-padded analysis type) | u64 k | u64 n_chunks |
 *   u64 n_dof | u64 n_nodes | digest[32] of the unit and request | u64 payload bytes |
 *   payload | BLAKE2b-256 (libsodium's crypto_generichash) of every byte before it.
 * Every number is written explicitly, little-endian: integers as u64, reals as the IEEE-754
 * binary64 bit pattern, complex values as (re, im) — never a struct dump, so a worker of
 * another build or machine reads the same values bit for bit. The reader checks bounds on
 * every read. */
#ifndef API_CHUNK_BLOB_H
#define API_CHUNK_BLOB_H

#include <complex.h>
#include <stddef.h>
#include <stdint.h>

#include "api/buf.h"
#include "core/eig.h"
#include "core/err.h"

#define API_CHUNK_DIGEST 32 /* bytes of the unit + request digest and of the checksum */

/* What a blob must match: the job's analysis, chunk, model size and unit + request. */
typedef struct api_chunk_id {
    const char *analysis;
    size_t k, n_chunks;
    size_t n_dof, n_nodes;
    unsigned char digest[API_CHUNK_DIGEST];
} api_chunk_id;

/* ---- writing: into an api_buf (sticky errors, api/buf.h) ------------------------------ */

/* Start a blob in b (empty, api_buf_init'd with API_MAX_CHUNK_BLOB_BYTES): the header. */
void api_blob_begin(api_buf *b, const api_chunk_id *id);
void api_blob_u64(api_buf *b, uint64_t v);
void api_blob_f64(api_buf *b, double v);
void api_blob_f64s(api_buf *b, const double *v, size_t n);
void api_blob_c128s(api_buf *b, const double complex *v, size_t n);
/* A chunk's share [*i0, *i1) of n work items (api_chunk_range, api/analysis.h), written as
 * the payload's first two numbers; the reader's twin checks them against the job's
 * ("the first <items> index is 3 in the blob, 4 in this job"). */
void api_blob_range(api_buf *b, size_t n, size_t k, size_t n_chunks, size_t *i0, size_t *i1);
/* A save_chunk of a chunk whose item i (of `items`) has not run: CORE_E_INVALID, so that no
 * worker ships empty results as a chunk's. */
core_code api_blob_not_run(core_err *err, size_t k, const char *items, size_t i);
/* A NUL-terminated string: its length, then its bytes. */
void api_blob_str(api_buf *b, const char *s);
/* Every member of m that its readers use: each mode (lambda, wd, wn, zeta, logdec, whirl,
 * whirl ratio, residual, shape, node whirl ratios), the overdamped roots, stable, max_real,
 * the solver and the spin. */
void api_blob_modes(api_buf *b, const core_modes *m);
/* Close the blob begun in b: the payload's length and the checksum. CORE_OK: *blob (len bytes,
 * free with api_free) taken from b; else b's sticky error (b freed either way). */
core_code api_blob_end(api_buf *b, unsigned char **blob, size_t *len, core_err *err);

/* ---- reading ------------------------------------------------------------------------- */

/* A cursor over a payload. Errors are sticky: the first failed read or check records its
 * detail and every later read yields 0; the analysis reads straight on and asks once
 * (api_blob_done). */
typedef struct api_blob_reader {
    const unsigned char *p;
    size_t len, pos;
    int bad;
    char detail[160];
} api_blob_reader;

/* Check blob (len bytes) against want — magic, version, analysis, k, n_chunks, n_dof,
 * n_nodes, unit and request, length, checksum, in that order — and set r to its payload.
 * CORE_E_INVALID with a detail naming the first mismatch. */
core_code api_blob_open(const unsigned char *blob,
                        size_t len,
                        const api_chunk_id *want,
                        api_blob_reader *r,
                        core_err *err);
/* A reread of the same payload (the second, committing pass of a load). */
void api_blob_rewind(api_blob_reader *r);

uint64_t api_blob_get_u64(api_blob_reader *r, const char *what);
double api_blob_get_f64(api_blob_reader *r, const char *what);
void api_blob_get_f64s(api_blob_reader *r, double *v, size_t n, const char *what);
void api_blob_get_c128s(api_blob_reader *r, double complex *v, size_t n, const char *what);
/* A count that must equal want (e.g. the chunk's first speed index): a mismatch fails r with
 * "<what> is <got> in the blob, <want> in this job". Returns the value read. */
uint64_t api_blob_expect(api_blob_reader *r, const char *what, uint64_t want);
void api_blob_expect_range(api_blob_reader *r,
                           const char *items,
                           size_t n,
                           size_t k,
                           size_t n_chunks,
                           size_t *i0,
                           size_t *i1);
/* A count at most max (e.g. modes found at a speed): larger fails r. Returns it, 0 on failure. */
size_t api_blob_get_count(api_blob_reader *r, const char *what, size_t max);
/* A count of items of item_bytes each that the rest of the payload can hold (so the caller may
 * allocate it): more fails r. Returns it, 0 on failure. */
size_t api_blob_get_len(api_blob_reader *r, const char *what, size_t item_bytes);
/* A string of at most cap - 1 bytes into s (cap bytes, NUL-terminated; "" on failure). */
void api_blob_get_str(api_blob_reader *r, char *s, size_t cap, const char *what);
/* Into m (n_dof, n_nodes and capacity as the blob's job): what api_blob_modes wrote. */
void api_blob_get_modes(api_blob_reader *r, core_modes *m, const char *what);
/* Fail r with a detail (printf-style), unless it failed already. */
void api_blob_fail(api_blob_reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* CORE_OK when every read succeeded and the payload was read to its end; else CORE_E_INVALID
 * at "chunk blob" with r's detail. */
core_code api_blob_done(const api_blob_reader *r, core_err *err);

#endif
