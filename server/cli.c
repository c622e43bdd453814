/* server/cli.c — analyze and validate: the same JSON in and out as the HTTP API, computed in
 * this process (a sweep optionally on --chunks threads, merged exactly as the server does). */
#include "server/cli.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/plot.h"
#include "api/problem.h"
#include "api/unit.h"
#include "server/cli_opt.h"
#include "server/quantities.h"

#define CLI_MAX_CHUNKS 64 /* largest --chunks */

core_code srv_cli_read_file(const char *path, size_t max, char **out, size_t *len, core_err *err)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t n = 0, cap = 0;
    *out = NULL;
    *len = 0;
    if (!f)
        return core_err_set(err, SRV_E_IO, "", "cannot open %s: %s", path, strerror(errno));
    for (;;) {
        if (n == cap) {
            size_t ncap = cap ? cap * 2 : 65536;
            char *nb;
            if (cap > max) {
                free(buf);
                fclose(f);
                return core_err_set(err, API_E_TOO_LARGE, "", "%s is larger than %zu bytes", path,
                                    max);
            }
            nb = realloc(buf, ncap + 1);
            if (!nb) {
                free(buf);
                fclose(f);
                return core_err_set(err, CORE_E_NOMEM, "", "out of memory reading %s", path);
            }
            buf = nb;
            cap = ncap;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        free(buf);
        fclose(f);
        return core_err_set(err, SRV_E_IO, "", "cannot read %s", path);
    }
    fclose(f);
    if (n > max) {
        free(buf);
        return core_err_set(err, API_E_TOO_LARGE, "", "%s is larger than %zu bytes", path, max);
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return CORE_OK;
}

/* Print a problem document for err (or rep) on stdout and return exit status 2. On stderr,
 * one line per error naming its JSON Pointer, as the document does
 * ("hydrorotor: /measurement/title: is required"). */
static int print_problem(core_code code, const char *detail, const api_report *rep)
{
    char *doc = api_problem_json(api_http_status(code), code, detail, NULL, rep);
    if (doc) {
        fputs(doc, stdout);
        fputc('\n', stdout);
        api_free(doc);
    }
    if (detail || !rep || rep->n == 0) {
        fprintf(stderr, "hydrorotor: %s\n", detail ? detail : "invalid input");
        return 2;
    }
    for (size_t i = 0; i < rep->n; i++) {
        const core_err *e = &rep->errors[i];
        /* "message" API_DETAIL_SEP "sentence" (api/json_check.h): both, the sentence after */
        size_t n = strcspn(e->detail, API_DETAIL_SEP);
        const char *sentence = e->detail[n] ? e->detail + n + 1 : "";
        fprintf(stderr, "hydrorotor: %s%s%.*s%s%s%s\n", e->where, e->where[0] ? ": " : "", (int)n,
                e->detail, sentence[0] ? " (" : "", sentence, sentence[0] ? ")" : "");
    }
    if (rep->n_dropped)
        fprintf(stderr, "hydrorotor: (and %zu more errors)\n", rep->n_dropped);
    return 2;
}

/* The subcommands' option tables (server/cli_opt.h): a new option is a row here and a case in
 * the command's loop. */
enum { ANALYZE_OUTPUT = 1, ANALYZE_SVG, ANALYZE_CHUNKS };
static const srv_opt analyze_opts[] = {
    {ANALYZE_OUTPUT, "-o", "RESULT.json", "write the result JSON to this file (default: stdout)"},
    {ANALYZE_SVG, "--svg", "DIR",
     "also write every plot of the analysis type as DIR/NAME.svg (DIR is created; "
     "mode shapes as mode-shape-N.svg; plots the result has no data for are skipped)"},
    {ANALYZE_CHUNKS, "--chunks", "N",
     "split a sweep over N threads, 1.." SRV_STR(
         CLI_MAX_CHUNKS) " (default 1; the result is the same to the bit)"},
    {0, NULL, NULL, NULL},
};
const srv_cmd srv_cli_analyze_cmd = {
    "analyze",
    "UNIT.json REQUEST.json",
    "Run one analysis of a unit here, without a server, and print its result JSON.",
    "UNIT.json is a unit definition, REQUEST.json an analysis request (its \"type\" picks "
    "modal, campbell, unbalance_response, static, sweep, transient, ...); both are the JSON "
    "of the HTTP API (docs/API.md, api/openapi.yaml). On a terminal, progress is shown on "
    "stderr. Bad input prints the problem document on stdout and one line per error, naming "
    "its JSON Pointer, on stderr.",
    analyze_opts,
    "hydrorotor analyze examples/kaplan_45mw.json examples/requests/kaplan_45mw_campbell.json \\\n"
    "    -o /tmp/campbell.json --svg /tmp/plots",
    "0 the result was written; 1 the analysis failed (its problem document on stdout) or a file\n"
    "could not be written; 2 bad input or command line (problem document on stdout)",
};
static const srv_opt validate_opts[] = {{0, NULL, NULL, NULL}};
const srv_cmd srv_cli_validate_cmd = {
    "validate",
    "UNIT.json",
    "Check a unit definition with every validation rule of the server; store nothing.",
    "Prints nothing and exits 0 when the unit is valid. Otherwise the problem document (as the "
    "HTTP API's 400/422 reply) goes to stdout and one line per error, naming its JSON Pointer, "
    "to stderr.",
    validate_opts,
    "hydrorotor validate examples/kaplan_45mw.json && echo valid",
    "0 valid; 2 invalid, unreadable, or bad command line",
};

/* A terminal's progress line is redrawn at most every CLI_PROGRESS_NS (10 times a second):
 * a job reports progress per step, thousands of times a second, and each redraw is a write
 * to the terminal. */
#define CLI_PROGRESS_NS 100000000LL

typedef struct cli_chunk {
    api_job *job;
    size_t k, n;
    int tty;
    int shown;          /* percentage last drawn, -1 before the first */
    long long shown_ns; /* CLOCK_MONOTONIC of that draw */
    core_code rc;
    core_err err;
    pthread_t thread;
} cli_chunk;

static long long now_ns(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0;
    return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int cli_progress(void *ctx, double fraction)
{
    cli_chunk *c = ctx;
    int pct = (int)(fraction * 100.0 + 0.5);
    long long t;
    if (!c->tty || c->k != 0) /* chunk 0 speaks for all: they run at the same pace */
        return 0;
    if (pct == c->shown)
        return 0;
    t = now_ns();
    if (c->shown >= 0 && t - c->shown_ns < CLI_PROGRESS_NS)
        return 0;
    fprintf(stderr, "\ranalyze: %3d%%", pct < 0 ? 0 : pct > 100 ? 100 : pct);
    c->shown = pct;
    c->shown_ns = t;
    return 0;
}

static void *chunk_main(void *arg)
{
    cli_chunk *c = arg;
    c->rc = api_job_run_chunk(c->job, c->k, c->n, cli_progress, c, &c->err);
    return NULL;
}

static int write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    int ok = f && fputs(text, f) >= 0;
    if (f && fclose(f) != 0)
        ok = 0;
    if (!ok)
        fprintf(stderr, "hydrorotor: cannot write %s: %s\n", path, strerror(errno));
    return ok;
}

static size_t count_modes(const char *result)
{
    cJSON *doc = cJSON_ParseWithLengthOpts(result, strlen(result), NULL, 0);
    size_t n = (size_t)cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "modes"));
    cJSON_Delete(doc);
    return n;
}

static int write_svgs(const char *dir, const char *type, const char *result, const char *unit)
{
    const char *const *names = api_plot_names(type);
    char path[4096];
    int ok = 1;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "hydrorotor: cannot create %s: %s\n", dir, strerror(errno));
        return 0;
    }
    for (size_t i = 0; names && names[i]; i++) {
        if (!api_plot_offered(type, names[i], result, strlen(result)))
            continue; /* an optional plot this result has no data for (e.g. supports) */
        int per_mode = strcmp(names[i], "mode-shape") == 0 || strcmp(names[i], "mode-orbits") == 0;
        size_t n = per_mode ? count_modes(result) : 1;
        for (size_t m = 1; m <= n; m++) {
            char *svg = NULL;
            core_err err;
            core_err_clear(&err);
            if (api_plot_svg(type, result, strlen(result), unit, strlen(unit), names[i],
                             per_mode ? m : 0, &svg, &err) != CORE_OK) {
                fprintf(stderr, "hydrorotor: plot %s: %s\n", names[i], err.detail);
                ok = 0;
                continue;
            }
            if (per_mode)
                snprintf(path, sizeof path, "%s/%s-%zu.svg", dir, names[i], m);
            else
                snprintf(path, sizeof path, "%s/%s.svg", dir, names[i]);
            ok &= write_text(path, svg);
            api_free(svg);
        }
    }
    return ok;
}

int srv_cli_analyze(int argc, char **argv)
{
    const char *unit_path = NULL, *req_path = NULL, *out_path = NULL, *svg_dir = NULL;
    long chunks_wanted = 1;
    char *unit = NULL, *request = NULL, *result = NULL;
    size_t unit_len = 0, req_len = 0, n;
    api_job *job = NULL;
    api_report rep;
    core_err err;
    cli_chunk *cs = NULL;
    int status = 0, tty = isatty(2);

    for (int i = 1;;) {
        const char *v;
        char msg[160], *end;
        int id = srv_opt_next(&srv_cli_analyze_cmd, argc, argv, &i, &v, msg, sizeof msg);
        if (id == SRV_OPT_END)
            break;
        switch (id) {
        case SRV_OPT_HELP:
            srv_cmd_help(&srv_cli_analyze_cmd, stdout);
            return 0;
        case SRV_OPT_ERROR:
            return srv_cmd_usage_error(&srv_cli_analyze_cmd, msg);
        case SRV_OPT_POSITIONAL:
            if (!unit_path)
                unit_path = v;
            else if (!req_path)
                req_path = v;
            else
                return srv_cmd_usage_error(&srv_cli_analyze_cmd, "too many arguments");
            break;
        case ANALYZE_OUTPUT:
            out_path = v;
            break;
        case ANALYZE_SVG:
            svg_dir = v;
            break;
        case ANALYZE_CHUNKS:
            chunks_wanted = strtol(v, &end, 10);
            if (!*v || *end || chunks_wanted < 1 || chunks_wanted > CLI_MAX_CHUNKS)
                return srv_cmd_usage_error(
                    &srv_cli_analyze_cmd,
                    "--chunks must be an integer in [1, " SRV_STR(CLI_MAX_CHUNKS) "]");
            break;
        default:
            return srv_cmd_usage_error(&srv_cli_analyze_cmd, "unhandled option");
        }
    }
    if (!unit_path || !req_path)
        return srv_cmd_usage_error(&srv_cli_analyze_cmd,
                                   "analyze needs UNIT.json and REQUEST.json");
    core_err_clear(&err);
    if (srv_cli_read_file(unit_path, API_MAX_BODY_BYTES, &unit, &unit_len, &err) != CORE_OK ||
        srv_cli_read_file(req_path, API_MAX_BODY_BYTES, &request, &req_len, &err) != CORE_OK) {
        status = print_problem(err.code == SRV_E_IO ? API_E_SYNTAX : err.code, err.detail, NULL);
        goto out;
    }
    api_report_init(&rep);
    if (srv_units_convert_text(API_DOC_UNIT, &unit, &unit_len, &rep) != CORE_OK ||
        srv_units_convert_text(API_DOC_REQUEST, &request, &req_len, &rep) != CORE_OK ||
        api_job_create(unit, unit_len, request, req_len, &job, &rep, NULL) != CORE_OK) {
        status = print_problem(rep.code, NULL, &rep);
        goto out;
    }
    n = api_job_max_chunks(job, (size_t)chunks_wanted);
    if (n < 1)
        n = 1;
    cs = calloc(n, sizeof *cs);
    if (!cs) {
        fprintf(stderr, "hydrorotor: out of memory\n");
        status = 1;
        goto out;
    }
    for (size_t k = 0; k < n; k++) {
        cs[k].job = job;
        cs[k].k = k;
        cs[k].n = n;
        cs[k].tty = tty;
        cs[k].shown = -1;
        core_err_clear(&cs[k].err);
    }
    /* chunks 1..n-1 on threads, chunk 0 here; a thread that cannot start runs here too */
    for (size_t k = 1; k < n; k++)
        if (pthread_create(&cs[k].thread, NULL, chunk_main, &cs[k]) != 0) {
            cs[k].thread = pthread_self();
            chunk_main(&cs[k]);
        }
    chunk_main(&cs[0]);
    for (size_t k = 1; k < n; k++)
        if (!pthread_equal(cs[k].thread, pthread_self()))
            pthread_join(cs[k].thread, NULL);
    if (tty)
        fprintf(stderr, "\ranalyze: 100%%\n");
    for (size_t k = 0; k < n; k++)
        if (cs[k].rc != CORE_OK) {
            err = cs[k].err;
            print_problem(err.code, err.detail[0] ? err.detail : "the analysis failed", NULL);
            status = 1;
            goto out;
        }
    if (api_job_finish(job, &result, &err) != CORE_OK) {
        print_problem(err.code, err.detail[0] ? err.detail : "the analysis failed", NULL);
        status = 1;
        goto out;
    }
    if (out_path) {
        char *text = malloc(strlen(result) + 2);
        if (!text || !write_text(out_path, strcat(strcpy(text, result), "\n")))
            status = 1;
        free(text);
    } else if (fputs(result, stdout) < 0 || fputc('\n', stdout) < 0 || fflush(stdout) != 0) {
        status = 1;
    }
    if (status == 0 && svg_dir && !write_svgs(svg_dir, api_job_type(job), result, unit))
        status = 1;
out:
    free(cs);
    api_free(result);
    api_job_destroy(job);
    free(unit);
    free(request);
    return status;
}

int srv_cli_validate(int argc, char **argv)
{
    const char *path = NULL;
    char *unit = NULL;
    size_t len = 0;
    api_unit *u = NULL;
    api_report rep;
    core_err err;
    int status = 0;
    for (int i = 1;;) {
        const char *v;
        char msg[160];
        int id = srv_opt_next(&srv_cli_validate_cmd, argc, argv, &i, &v, msg, sizeof msg);
        if (id == SRV_OPT_END)
            break;
        if (id == SRV_OPT_HELP) {
            srv_cmd_help(&srv_cli_validate_cmd, stdout);
            return 0;
        }
        if (id == SRV_OPT_ERROR)
            return srv_cmd_usage_error(&srv_cli_validate_cmd, msg);
        if (id != SRV_OPT_POSITIONAL || path)
            return srv_cmd_usage_error(&srv_cli_validate_cmd,
                                       "validate needs exactly one UNIT.json");
        path = v;
    }
    if (!path)
        return srv_cmd_usage_error(&srv_cli_validate_cmd, "validate needs exactly one UNIT.json");
    core_err_clear(&err);
    if (srv_cli_read_file(path, API_MAX_BODY_BYTES, &unit, &len, &err) != CORE_OK)
        return print_problem(err.code == SRV_E_IO ? API_E_SYNTAX : err.code, err.detail, NULL);
    api_report_init(&rep);
    if (srv_units_convert_text(API_DOC_UNIT, &unit, &len, &rep) != CORE_OK ||
        api_unit_parse(unit, len, &u, &rep) != CORE_OK)
        status = print_problem(rep.code, NULL, &rep);
    else
        srv_units_print_warnings(unit, len);
    api_unit_destroy(u);
    free(unit);
    return status;
}
