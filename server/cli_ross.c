/* server/cli_ross.c — hydrorotor import ross / export ross (server/cli_ross.h). */
#include "server/cli_ross.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/limits.h"
#include "api/problem.h"
#include "api/ross.h"
#include "server/cli.h"

int srv_cli_ross(int argc, char **argv)
{
    int export = argc > 0 && strcmp(argv[0], "export") == 0;
    const char *in = NULL, *out = NULL;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            out = argv[++i];
        else if (!in)
            in = argv[i];
        else
            in = NULL, i = argc;
    }
    if (argc < 3 || strcmp(argv[1], "ross") != 0 || !in) {
        fprintf(stderr, "usage: hydrorotor import ross ROTOR.json [-o UNIT.json]\n"
                        "       hydrorotor export ross UNIT.json [-o ROTOR.json]\n");
        return 2;
    }
    char *text = NULL, *doc = NULL, *warn = NULL;
    size_t len = 0;
    core_err err;
    core_err_clear(&err);
    api_report rep;
    api_report_init(&rep);
    int status = 0;
    core_code rc = srv_cli_read_file(in, API_MAX_BODY_BYTES, &text, &len, &err);
    if (rc != CORE_OK)
        api_report_add(&rep, rc == SRV_E_IO ? API_E_SYNTAX : rc, "", "%s", err.detail);
    else
        rc = export ? api_ross_export(text, len, &doc, &warn, &rep)
                    : api_ross_import(text, len, &doc, &warn, &rep);
    if (rc != CORE_OK) {
        char *p = api_problem_json(api_http_status(rep.code), rep.code, NULL, NULL, &rep);
        if (p)
            puts(p);
        api_free(p);
        fprintf(stderr, "hydrorotor: %s\n", rep.n ? rep.errors[0].detail : "invalid input");
        status = 2;
    } else {
        fprintf(stderr, "%s\n", warn);
        FILE *f = out ? fopen(out, "wb") : stdout;
        if (!f || fputs(doc, f) < 0 || fputc('\n', f) < 0 || (out && fclose(f) != 0)) {
            fprintf(stderr, "hydrorotor: cannot write %s: %s\n", out ? out : "stdout",
                    strerror(errno));
            status = 1;
        }
    }
    api_free(doc);
    api_free(warn);
    free(text);
    return status;
}
