/* server/cli_design.c — hydrorotor import ross / export ross and report (server/cli_design.h). */
#include "server/cli_design.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/design_report.h"
#include "api/job.h"
#include "api/limits.h"
#include "api/problem.h"
#include "api/ross.h"
#include "server/cli.h"

/* The input file and -o from argv[first ..]; 0 when the arguments do not fit. */
static int parse_args(int argc, char **argv, int first, const char **in, const char **out)
{
    *in = *out = NULL;
    for (int i = first; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            *out = argv[++i];
        else if (!*in)
            *in = argv[i];
        else
            return 0;
    }
    return *in != NULL;
}

/* The converter's input read from path into *text (free()); 0 with rep filled on failure. */
static int read_input(const char *path, char **text, size_t *len, api_report *rep)
{
    core_err err;
    core_err_clear(&err);
    api_report_init(rep);
    core_code rc = srv_cli_read_file(path, API_MAX_BODY_BYTES, text, len, &err);
    if (rc != CORE_OK)
        api_report_add(rep, rc == SRV_E_IO ? API_E_SYNTAX : rc, "", "%s", err.detail);
    return rc == CORE_OK;
}

/* Print rep's problem document on stdout; exit status 2 (bad input) or 1 (a computation). */
static int problem(const api_report *rep)
{
    char *p = api_problem_json(api_http_status(rep->code), rep->code, NULL, NULL, rep);
    if (p)
        puts(p);
    api_free(p);
    fprintf(stderr, "hydrorotor: %s\n", rep->n ? rep->errors[0].detail : "invalid input");
    return api_http_status(rep->code) < 500 ? 2 : 1;
}

/* text to path (NULL: stdout); exit status 0 or 1. */
static int write_out(const char *path, const char *text)
{
    FILE *f = path ? fopen(path, "wb") : stdout;
    if (!f || fputs(text, f) < 0 || (path && fclose(f) != 0)) {
        fprintf(stderr, "hydrorotor: cannot write %s: %s\n", path ? path : "stdout",
                strerror(errno));
        return 1;
    }
    return 0;
}

int srv_cli_ross(int argc, char **argv)
{
    int export = argc > 0 && strcmp(argv[0], "export") == 0;
    const char *in, *out;
    if (argc < 3 || strcmp(argv[1], "ross") != 0 || !parse_args(argc, argv, 2, &in, &out)) {
        fprintf(stderr, "usage: hydrorotor import ross ROTOR.json [-o UNIT.json]\n"
                        "       hydrorotor export ross UNIT.json [-o ROTOR.json]\n");
        return 2;
    }
    char *text = NULL, *doc = NULL, *warn = NULL;
    size_t len = 0;
    api_report rep;
    int status;
    if (!read_input(in, &text, &len, &rep) ||
        (export ? api_ross_export(text, len, &doc, &warn, &rep)
                : api_ross_import(text, len, &doc, &warn, &rep)) != CORE_OK) {
        status = problem(&rep);
    } else {
        fprintf(stderr, "%s\n", warn);
        status = write_out(out, doc);
    }
    api_free(doc);
    api_free(warn);
    free(text);
    return status;
}

int srv_cli_report(int argc, char **argv)
{
    const char *in, *out;
    if (!parse_args(argc, argv, 1, &in, &out)) {
        fprintf(stderr, "usage: hydrorotor report UNIT.json [-o REPORT.html]\n");
        return 2;
    }
    char *text = NULL, *html = NULL;
    size_t len = 0;
    api_report rep;
    int status;
    if (!read_input(in, &text, &len, &rep) ||
        api_design_report(text, len, in, &html, &rep) != CORE_OK)
        status = problem(&rep);
    else
        status = write_out(out, html);
    api_free(html);
    free(text);
    return status;
}
