/* api/analysis/bearing/bearing_coefficients.c — the row's operations of "bearing_coefficients".
 * The work is the geometry-bearing tables the generic job builds for every API_AN_REQUEST row
 * (env->brg, owned by the job): this analysis runs and reports exactly them. Its chunks are
 * whole bearings (api/bearing_int.h), so a chunk's blob is its bearings' rows. */
#include "api/analysis/bearing/bearing.h"
#include "api/bearing_int.h"
#include "api/chunk_blob.h"
#include "core/mem.h"

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    (void)rep;
    *state = env->brg;
    return CORE_OK;
}

static size_t max_chunks(const void *s, size_t max)
{
    return api_bearing_job_max_chunks(s, max);
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    return api_bearing_job_run(s, k, n_chunks, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_bearing_job_finish(s, out, err);
}

/* The 23 reals of one row, in this order both ways (its 3 counts follow them). */
#define ROW_REALS 23
static void row_reals(const core_bearing_result *r, double v[ROW_REALS])
{
    const double head[10] = {
        r->omega,    r->load[0],  r->load[1],      r->ex,        r->ey, r->eccentricity_ratio,
        r->attitude, r->min_film, r->max_pressure, r->power_loss};
    for (int i = 0; i < 10; i++)
        v[i] = head[i];
    v[10] = r->coef.omega;
    for (int i = 0; i < 4; i++) {
        v[11 + i] = r->coef.k[i / 2][i % 2];
        v[15 + i] = r->coef.c[i / 2][i % 2];
        v[19 + i] = r->coef.m[i / 2][i % 2];
    }
}

static void row_from_reals(core_bearing_result *r, const double v[ROW_REALS])
{
    double *head[10] = {
        &r->omega,    &r->load[0],  &r->load[1],      &r->ex,        &r->ey, &r->eccentricity_ratio,
        &r->attitude, &r->min_film, &r->max_pressure, &r->power_loss};
    for (int i = 0; i < 10; i++)
        *head[i] = v[i];
    r->coef.omega = v[10];
    for (int i = 0; i < 4; i++) {
        r->coef.k[i / 2][i % 2] = v[11 + i];
        r->coef.c[i / 2][i % 2] = v[15 + i];
        r->coef.m[i / 2][i % 2] = v[19 + i];
    }
}

/* A chunk's blob: its bearing range, per bearing its unit index and every row (the result's
 * reals, iterations, clamped, solved); with the first bearing also the kept pressure field
 * (films and bearing length), which finish reports. */
static core_code save_chunk(const void *p, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    const api_bearing_job *bj = p;
    size_t e0, e1;
    api_bearing_job_chunk_entries(bj, k, n_chunks, &e0, &e1);
    api_blob_u64(w, e0);
    api_blob_u64(w, e1);
    for (size_t e = e0; e < e1; e++) {
        const brg_entry *en = &bj->ent[e];
        if (!en->done)
            return api_blob_not_run(err, k, "bearing", e);
        api_blob_u64(w, en->bearing);
        for (size_t r = 0; r < bj->n_rows; r++) {
            double v[ROW_REALS];
            row_reals(&en->res[r], v);
            api_blob_f64s(w, v, ROW_REALS);
            api_blob_u64(w, en->res[r].iterations);
            api_blob_u64(w, en->clamped[r]);
            api_blob_u64(w, en->solved[r]);
        }
    }
    if (e0 == 0 && e1 > 0) {
        api_blob_f64(w, bj->length);
        api_blob_u64(w, bj->n_films);
        for (size_t f = 0; f < bj->n_films; f++) {
            const brg_film *fl = &bj->films[f];
            api_blob_u64(w, fl->nt);
            api_blob_u64(w, fl->nz);
            api_blob_f64(w, fl->theta0);
            api_blob_f64(w, fl->arc);
            api_blob_f64s(w, fl->p, fl->nt * fl->nz);
        }
    }
    return CORE_OK;
}

static void films_free(brg_film *films, size_t n)
{
    for (size_t f = 0; films && f < n; f++)
        core_free(films[f].p);
    core_free(films);
}

/* The pressure field of the blob (first bearing's chunk) into new storage; swapped in by
 * the caller on commit, so a failed load leaves the job's as it was. */
static core_code read_films(api_blob_reader *r, brg_film **out, size_t *n_out, core_err *err)
{
    *out = NULL;
    *n_out = 0;
    size_t nf = api_blob_get_len(r, "the pressure films", 4 * 8);
    brg_film *films = core_calloc(nf ? nf : 1, sizeof *films);
    if (!films)
        return core_err_set(err, CORE_E_NOMEM, "bearing_coefficients", "out of memory");
    for (size_t f = 0; f < nf && !r->bad; f++) {
        brg_film *fl = &films[f];
        size_t nt = api_blob_get_count(r, "a film's nodes along the arc", SIZE_MAX);
        size_t nz = api_blob_get_count(r, "a film's nodes along the length", SIZE_MAX);
        fl->theta0 = api_blob_get_f64(r, "a film's start angle");
        fl->arc = api_blob_get_f64(r, "a film's arc");
        if (!r->bad && nt && nz > (r->len - r->pos) / 8 / nt)
            api_blob_fail(r, "a film's %zu x %zu pressures exceed the blob", nt, nz);
        fl->nt = r->bad ? 0 : nt;
        fl->nz = r->bad ? 0 : nz;
        size_t cells = fl->nt * fl->nz;
        fl->p = core_malloc((cells ? cells : 1) * sizeof *fl->p);
        if (!fl->p) {
            films_free(films, nf);
            return core_err_set(err, CORE_E_NOMEM, "bearing_coefficients", "out of memory");
        }
        api_blob_get_f64s(r, fl->p, r->bad ? 0 : cells, "a film's pressures");
    }
    *out = films;
    *n_out = nf;
    return CORE_OK;
}

static core_code
load_chunk(void *p, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    api_bearing_job *bj = p;
    size_t e0, e1;
    api_bearing_job_chunk_entries(bj, k, n_chunks, &e0, &e1);
    api_blob_expect(r, "the chunk's first bearing", e0);
    api_blob_expect(r, "the chunk's end bearing", e1);
    for (size_t e = e0; e < e1 && !r->bad; e++) {
        brg_entry *en = &bj->ent[e];
        api_blob_expect(r, "a bearing's index in the unit", en->bearing);
        for (size_t row = 0; row < bj->n_rows && !r->bad; row++) {
            double v[ROW_REALS];
            api_blob_get_f64s(r, v, ROW_REALS, "a bearing's row");
            size_t it = api_blob_get_count(r, "a row's iterations", SIZE_MAX);
            size_t cl = api_blob_get_count(r, "a row's clamped flag", 1);
            size_t so = api_blob_get_count(r, "a row's solved flag", 1);
            if (commit && !r->bad) {
                row_from_reals(&en->res[row], v);
                en->res[row].iterations = it;
                en->clamped[row] = (unsigned char)cl;
                en->solved[row] = (unsigned char)so;
            }
        }
        if (commit && !r->bad)
            en->done = 1;
    }
    if (e0 == 0 && e1 > 0 && !r->bad) {
        double length = api_blob_get_f64(r, "the first bearing's length");
        brg_film *films;
        size_t nf;
        core_code rc = read_films(r, &films, &nf, err);
        if (rc != CORE_OK)
            return rc;
        if (commit && !r->bad) {
            films_free(bj->films, bj->n_films);
            bj->films = films;
            bj->n_films = nf;
            bj->length = length;
        } else {
            films_free(films, nf);
        }
    }
    return CORE_OK;
}

/* "bearing", "frequency_dependent": api_bearing_request_parse checks the member names */
static const api_request_shape shape = {API_ANALYSIS_BEARING_COEFFICIENTS,
                                        NULL,
                                        API_SPEEDS_ONE_OR_RANGE,
                                        1,
                                        api_bearing_request_parse,
                                        NULL,
                                        NULL};

/* destroy NULL: the tables are the job's */
const api_analysis_ops api_bearing_coefficients_ops = {&shape, create, max_chunks, run_chunk,
                                                       finish, NULL,   save_chunk, load_chunk};
