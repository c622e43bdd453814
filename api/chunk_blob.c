/* api/chunk_blob.c — framing, writing and bounds-checked reading of chunk blobs (see
 * api/chunk_blob.h). */
#include "api/chunk_blob.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <sodium.h>

#include "api/analysis.h"
#include "api/limits.h"

/* binary64 in a uint64_t bit for bit (the blob's reals are IEEE-754, whatever writes them) */
_Static_assert(sizeof(double) == sizeof(uint64_t), "double is not 64 bits");

static const unsigned char magic[8] = {'H', 'R', 'C', 'H', 'U', 'N', 'K', 0};
#define VERSION    1u
#define NAME_BYTES 32
/* magic, version, name, k, n_chunks, n_dof, n_nodes, digest, payload length */
#define HEADER_BYTES (8 + 4 + NAME_BYTES + 4 * 8 + API_CHUNK_DIGEST + 8)
#define LEN_AT       (HEADER_BYTES - 8)

static void put_le(unsigned char *p, uint64_t v, int n)
{
    for (int i = 0; i < n; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static uint64_t get_le(const unsigned char *p, int n)
{
    uint64_t v = 0;
    for (int i = 0; i < n; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

void api_blob_u64(api_buf *b, uint64_t v)
{
    unsigned char p[8];
    put_le(p, v, 8);
    api_buf_append(b, (const char *)p, 8);
}

void api_blob_f64(api_buf *b, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    api_blob_u64(b, u);
}

void api_blob_f64s(api_buf *b, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        api_blob_f64(b, v[i]);
}

void api_blob_c128s(api_buf *b, const double complex *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        api_blob_f64(b, creal(v[i]));
        api_blob_f64(b, cimag(v[i]));
    }
}

void api_blob_range(api_buf *b, size_t n, size_t k, size_t n_chunks, size_t *i0, size_t *i1)
{
    api_chunk_range(n, k, n_chunks, i0, i1);
    api_blob_u64(b, *i0);
    api_blob_u64(b, *i1);
}

core_code api_blob_not_run(core_err *err, size_t k, const char *items, size_t i)
{
    return core_err_set(err, CORE_E_INVALID, "api_job_save_chunk",
                        "chunk %zu has not run (%s %zu has no result)", k, items, i);
}

void api_blob_str(api_buf *b, const char *s)
{
    size_t n = strlen(s);
    api_blob_u64(b, n);
    api_buf_append(b, s, n);
}

void api_blob_begin(api_buf *b, const api_chunk_id *id)
{
    unsigned char h[HEADER_BYTES] = {0}, *p = h;
    memcpy(p, magic, 8);
    put_le(p + 8, VERSION, 4);
    p += 12;
    size_t n = strlen(id->analysis);
    memcpy(p, id->analysis, n < NAME_BYTES ? n : NAME_BYTES - 1);
    p += NAME_BYTES;
    const size_t v[4] = {id->k, id->n_chunks, id->n_dof, id->n_nodes};
    for (int i = 0; i < 4; i++, p += 8)
        put_le(p, v[i], 8);
    memcpy(p, id->digest, API_CHUNK_DIGEST); /* the payload length follows, set by end */
    api_buf_append(b, (const char *)h, sizeof h);
}

void api_blob_modes(api_buf *b, const core_modes *m)
{
    api_blob_f64(b, m->omega);
    api_blob_u64(b, m->n_modes);
    for (size_t i = 0; i < m->n_modes; i++) {
        const core_mode *md = &m->modes[i];
        api_blob_c128s(b, &md->lambda, 1);
        const double r[6] = {md->wd, md->wn, md->zeta, md->logdec, md->whirl_ratio, md->residual};
        api_blob_f64s(b, r, 6);
        api_blob_u64(b, (uint64_t)md->whirl);
        api_blob_c128s(b, md->shape, m->n_dof);
        api_blob_f64s(b, md->node_whirl_ratio, m->n_nodes);
    }
    api_blob_u64(b, m->n_overdamped);
    api_blob_c128s(b, m->overdamped, m->n_overdamped);
    api_blob_u64(b, (uint64_t)m->stable);
    api_blob_f64(b, m->max_real);
    api_blob_u64(b, (uint64_t)m->solver);
}

core_code api_blob_end(api_buf *b, unsigned char **blob, size_t *len, core_err *err)
{
    *blob = NULL;
    *len = 0;
    /* room for the checksum first, so a full buffer fails before it is written */
    unsigned char sum[API_CHUNK_DIGEST] = {0};
    if (b->code == CORE_OK && b->len >= HEADER_BYTES) {
        put_le((unsigned char *)b->data + LEN_AT, b->len - HEADER_BYTES, 8);
        crypto_generichash(sum, sizeof sum, (const unsigned char *)b->data, b->len, NULL, 0);
    }
    api_buf_append(b, (const char *)sum, sizeof sum);
    size_t n = b->len;
    char *text = NULL;
    core_code rc = api_buf_take(b, &text, "chunk blob", err);
    if (rc != CORE_OK)
        return rc;
    *blob = (unsigned char *)text;
    *len = n;
    return CORE_OK;
}

/* ---- reading ------------------------------------------------------------------------- */

void api_blob_fail(api_blob_reader *r, const char *fmt, ...)
{
    if (r->bad)
        return;
    r->bad = 1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->detail, sizeof r->detail, fmt, ap);
    va_end(ap);
}

static core_code refuse(core_err *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static core_code refuse(core_err *err, const char *fmt, ...)
{
    char d[200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d, sizeof d, fmt, ap);
    va_end(ap);
    return core_err_set(err, CORE_E_INVALID, "chunk blob", "%s", d);
}

core_code api_blob_open(const unsigned char *blob,
                        size_t len,
                        const api_chunk_id *want,
                        api_blob_reader *r,
                        core_err *err)
{
    memset(r, 0, sizeof *r);
    if (!blob || len < HEADER_BYTES + API_CHUNK_DIGEST)
        return refuse(err, "%zu bytes are too short for a chunk blob (%d at least)", len,
                      HEADER_BYTES + API_CHUNK_DIGEST);
    if (memcmp(blob, magic, 8) != 0)
        return refuse(err, "not a chunk blob (no HRCHUNK magic)");
    uint64_t version = get_le(blob + 8, 4);
    if (version != VERSION)
        return refuse(err, "format version %llu, this build reads %u", (unsigned long long)version,
                      VERSION);
    const unsigned char *p = blob + 12;
    char name[NAME_BYTES + 1] = {0};
    memcpy(name, p, NAME_BYTES);
    if (strcmp(name, want->analysis) != 0)
        return refuse(err, "analysis is \"%s\" in the blob, \"%s\" in this job", name,
                      want->analysis);
    p += NAME_BYTES;
    static const char *const what[4] = {"chunk k", "n_chunks", "n_dof (model size)",
                                        "n_nodes (model size)"};
    const size_t v[4] = {want->k, want->n_chunks, want->n_dof, want->n_nodes};
    for (int i = 0; i < 4; i++, p += 8) {
        uint64_t got = get_le(p, 8);
        if (got != v[i])
            return refuse(err, "%s is %llu in the blob, %zu in this job", what[i],
                          (unsigned long long)got, v[i]);
    }
    if (memcmp(p, want->digest, API_CHUNK_DIGEST) != 0)
        return refuse(err, "the blob was made from another unit or request (digest differs)");
    uint64_t n = get_le(blob + LEN_AT, 8);
    if (n != len - HEADER_BYTES - API_CHUNK_DIGEST)
        return refuse(err,
                      "the header announces %llu payload bytes, the blob holds %zu (truncated?)",
                      (unsigned long long)n, len - HEADER_BYTES - API_CHUNK_DIGEST);
    unsigned char sum[API_CHUNK_DIGEST];
    crypto_generichash(sum, sizeof sum, blob, len - API_CHUNK_DIGEST, NULL, 0);
    if (sodium_memcmp(sum, blob + len - API_CHUNK_DIGEST, API_CHUNK_DIGEST) != 0)
        return refuse(err, "checksum mismatch: the blob is corrupted");
    r->p = blob + HEADER_BYTES;
    r->len = (size_t)n;
    return CORE_OK;
}

void api_blob_rewind(api_blob_reader *r)
{
    r->pos = 0;
    r->bad = 0;
    r->detail[0] = '\0';
}

/* The next n bytes, or NULL after failing r (what: the item being read). */
static const unsigned char *take(api_blob_reader *r, size_t n, const char *what)
{
    if (r->bad)
        return NULL;
    if (n > r->len - r->pos) {
        api_blob_fail(r, "the payload ends inside %s (offset %zu of %zu)", what, r->pos, r->len);
        return NULL;
    }
    const unsigned char *p = r->p + r->pos;
    r->pos += n;
    return p;
}

uint64_t api_blob_get_u64(api_blob_reader *r, const char *what)
{
    const unsigned char *p = take(r, 8, what);
    return p ? get_le(p, 8) : 0;
}

double api_blob_get_f64(api_blob_reader *r, const char *what)
{
    uint64_t u = api_blob_get_u64(r, what);
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

void api_blob_get_f64s(api_blob_reader *r, double *v, size_t n, const char *what)
{
    if (n > (r->len - r->pos) / 8) /* checked once, before anything is written */
        api_blob_fail(r, "the payload ends inside %s (%zu values)", what, n);
    for (size_t i = 0; i < n && !r->bad; i++)
        v[i] = api_blob_get_f64(r, what);
}

void api_blob_get_c128s(api_blob_reader *r, double complex *v, size_t n, const char *what)
{
    if (n > (r->len - r->pos) / 16)
        api_blob_fail(r, "the payload ends inside %s (%zu complex values)", what, n);
    for (size_t i = 0; i < n && !r->bad; i++) {
        /* a complex is an array of two reals (C11 6.2.5): set both parts bit for bit (re + im I
         * loses a -0 or an infinite part; glibc defines CMPLX for gcc only, not for clang's
         * fuzz build) */
        double *part = (double *)&v[i];
        part[0] = api_blob_get_f64(r, what);
        part[1] = api_blob_get_f64(r, what);
    }
}

uint64_t api_blob_expect(api_blob_reader *r, const char *what, uint64_t want)
{
    uint64_t got = api_blob_get_u64(r, what);
    if (!r->bad && got != want)
        api_blob_fail(r, "%s is %llu in the blob, %llu in this job", what, (unsigned long long)got,
                      (unsigned long long)want);
    return got;
}

void api_blob_expect_range(api_blob_reader *r,
                           const char *items,
                           size_t n,
                           size_t k,
                           size_t n_chunks,
                           size_t *i0,
                           size_t *i1)
{
    char what[64];
    api_chunk_range(n, k, n_chunks, i0, i1);
    snprintf(what, sizeof what, "the first %s index", items);
    api_blob_expect(r, what, *i0);
    snprintf(what, sizeof what, "the end %s index", items);
    api_blob_expect(r, what, *i1);
}

size_t api_blob_get_count(api_blob_reader *r, const char *what, size_t max)
{
    uint64_t got = api_blob_get_u64(r, what);
    if (!r->bad && got > max)
        api_blob_fail(r, "%s is %llu in the blob, at most %zu here", what, (unsigned long long)got,
                      max);
    return r->bad ? 0 : (size_t)got;
}

size_t api_blob_get_len(api_blob_reader *r, const char *what, size_t item_bytes)
{
    uint64_t got = api_blob_get_u64(r, what);
    if (!r->bad && got > (r->len - r->pos) / item_bytes)
        api_blob_fail(r, "%s: %llu items do not fit the %zu bytes left", what,
                      (unsigned long long)got, r->len - r->pos);
    return r->bad ? 0 : (size_t)got;
}

void api_blob_get_str(api_blob_reader *r, char *s, size_t cap, const char *what)
{
    size_t n = api_blob_get_count(r, what, cap - 1);
    const unsigned char *p = take(r, n, what);
    if (p)
        memcpy(s, p, n);
    s[p ? n : 0] = '\0';
}

void api_blob_get_modes(api_blob_reader *r, core_modes *m, const char *what)
{
    m->omega = api_blob_get_f64(r, what);
    m->n_modes = api_blob_get_count(r, what, m->max_modes);
    for (size_t i = 0; i < m->n_modes && !r->bad; i++) {
        core_mode *md = &m->modes[i];
        api_blob_get_c128s(r, &md->lambda, 1, what);
        double v[6];
        api_blob_get_f64s(r, v, 6, what);
        md->wd = v[0];
        md->wn = v[1];
        md->zeta = v[2];
        md->logdec = v[3];
        md->whirl_ratio = v[4];
        md->residual = v[5];
        md->whirl = (core_whirl)api_blob_get_count(r, what, CORE_WHIRL_PLANAR);
        api_blob_get_c128s(r, md->shape, m->n_dof, what);
        api_blob_get_f64s(r, md->node_whirl_ratio, m->n_nodes, what);
    }
    m->n_overdamped = api_blob_get_count(r, what, 2 * m->n_dof); /* core_modes_create's room */
    api_blob_get_c128s(r, m->overdamped, m->n_overdamped, what);
    m->stable = (int)api_blob_get_count(r, what, 1);
    m->max_real = api_blob_get_f64(r, what);
    m->solver = (core_eig_solver)api_blob_get_count(r, what, CORE_EIG_BANDED);
    if (r->bad)
        m->n_modes = m->n_overdamped = 0;
}

core_code api_blob_done(const api_blob_reader *r, core_err *err)
{
    if (r->bad)
        return refuse(err, "%s", r->detail);
    if (r->pos != r->len)
        return refuse(err, "%zu bytes of the payload were not read", r->len - r->pos);
    return CORE_OK;
}
