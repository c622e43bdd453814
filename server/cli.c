/* server/cli.c — analyze and validate: the same JSON in and out as the HTTP API, computed in
 * this process (a sweep optionally on --chunks threads, merged exactly as the server does). */
#include "server/cli.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/limits.h"
#include "api/plot.h"
#include "api/problem.h"
#include "api/unit.h"

#define CLI_MAX_CHUNKS 64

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

/* Print a problem document for err (or rep) on stdout and return exit status 2. */
static int print_problem(core_code code, const char *detail, const api_report *rep)
{
    char *doc = api_problem_json(api_http_status(code), code, detail, NULL, rep);
    if (doc) {
        fputs(doc, stdout);
        fputc('\n', stdout);
        api_free(doc);
    }
    fprintf(stderr, "hydrorotor: %s\n",
            detail ? detail : (rep && rep->n ? rep->errors[0].detail : "invalid input"));
    return 2;
}

static int usage(const char *msg)
{
    fprintf(stderr,
            "hydrorotor: %s\nusage: hydrorotor analyze UNIT.json REQUEST.json [-o RESULT.json] "
            "[--svg DIR] [--chunks N]\n       hydrorotor validate UNIT.json\n",
            msg);
    return 2;
}

typedef struct cli_chunk {
    api_job *job;
    size_t k, n;
    int tty;
    core_code rc;
    core_err err;
    pthread_t thread;
} cli_chunk;

static int cli_progress(void *ctx, double fraction)
{
    cli_chunk *c = ctx;
    if (c->tty && c->k == 0) /* chunk 0 speaks for all: they run at the same pace */
        fprintf(stderr, "\ranalyze: %3.0f%%", fraction * 100.0);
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

    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            out_path = argv[++i];
        else if (strcmp(argv[i], "--svg") == 0 && i + 1 < argc)
            svg_dir = argv[++i];
        else if (strcmp(argv[i], "--chunks") == 0 && i + 1 < argc) {
            char *end;
            chunks_wanted = strtol(argv[++i], &end, 10);
            if (*end || chunks_wanted < 1 || chunks_wanted > CLI_MAX_CHUNKS)
                return usage("--chunks must be an integer in [1, 64]");
        } else if (argv[i][0] == '-' && argv[i][1])
            return usage("unknown option");
        else if (!unit_path)
            unit_path = argv[i];
        else if (!req_path)
            req_path = argv[i];
        else
            return usage("too many arguments");
    }
    if (!unit_path || !req_path)
        return usage("analyze needs UNIT.json and REQUEST.json");
    core_err_clear(&err);
    if (srv_cli_read_file(unit_path, API_MAX_BODY_BYTES, &unit, &unit_len, &err) != CORE_OK ||
        srv_cli_read_file(req_path, API_MAX_BODY_BYTES, &request, &req_len, &err) != CORE_OK) {
        status = print_problem(err.code == SRV_E_IO ? API_E_SYNTAX : err.code, err.detail, NULL);
        goto out;
    }
    api_report_init(&rep);
    if (api_job_create(unit, unit_len, request, req_len, &job, &rep, NULL) != CORE_OK) {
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
    char *unit = NULL;
    size_t len = 0;
    api_unit *u = NULL;
    api_report rep;
    core_err err;
    int status = 0;
    if (argc != 2)
        return usage("validate needs exactly one UNIT.json");
    core_err_clear(&err);
    if (srv_cli_read_file(argv[1], API_MAX_BODY_BYTES, &unit, &len, &err) != CORE_OK)
        return print_problem(err.code == SRV_E_IO ? API_E_SYNTAX : err.code, err.detail, NULL);
    api_report_init(&rep);
    if (api_unit_parse(unit, len, &u, &rep) != CORE_OK)
        status = print_problem(rep.code, NULL, &rep);
    api_unit_destroy(u);
    free(unit);
    return status;
}
