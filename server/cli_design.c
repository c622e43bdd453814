/* server/cli_design.c — hydrorotor import ross / export ross and report (server/cli_design.h). */
#include "server/cli_design.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/analysis/design/design_report.h"
#include "api/job.h"
#include "api/limits.h"
#include "api/problem.h"
#include "api/ross.h"
#include "server/cli.h"
#include "server/cli_opt.h"

enum { DESIGN_OUT = 1 };

/* import/export's and report's options (server/cli_opt.h) */
static const srv_opt convert_opts[] = {
    {DESIGN_OUT, "-o", "FILE", "write the converted document to FILE (default: stdout)"},
    {0, NULL, NULL, NULL},
};
static const srv_opt report_opts[] = {
    {DESIGN_OUT, "-o", "REPORT.html", "write the report to this file (default: stdout)"},
    {0, NULL, NULL, NULL},
};
const srv_cmd srv_cli_import_cmd = {
    "import",
    "ross ROTOR.json",
    "Convert a ROSS rotor file (Rotor.save's JSON) into a hydrorotor unit.",
    "Shaft elements become sections (tapered ones four uniform sections of the same mass; "
    "elements sharing a node number one section with an equivalent material), disks rigid "
    "bodies, bearings and seals bearings to ground with their speed tables. Node 0 is the top "
    "of the unit, z runs down. Every element or field not mapped is listed in the warnings[] "
    "array printed on stderr, with its pointer into the ROSS file.",
    convert_opts,
    "hydrorotor import ross rotor.json -o unit.json && hydrorotor validate unit.json",
    "0 converted; 1 the output could not be written; 2 bad input or command line (problem "
    "document on stdout)",
};
const srv_cmd srv_cli_export_cmd = {
    "export",
    "ross UNIT.json",
    "Convert a hydrorotor unit into a ROSS rotor file (the JSON Rotor.load reads).",
    "What ROSS has no element for (bearing supports, geometry-only bearings, generator and "
    "turbine models) is listed in the warnings[] array printed on stderr.",
    convert_opts,
    "hydrorotor export ross examples/kaplan_45mw.json -o rotor.json",
    "0 converted; 1 the output could not be written; 2 bad input or command line (problem "
    "document on stdout)",
};
const srv_cmd srv_cli_report_cmd = {
    "report",
    "UNIT.json",
    "Write the unit's design report: one self-contained, printable HTML page.",
    "Runs modal at rated speed, Campbell to runaway with separation margins, the undamped "
    "critical speed map and the unbalance response (and, where the unit has them, the "
    "stationary point under magnetic pull with its stability and a turbine rub check), and "
    "tabulates them with the unit drawing "
    "(inline SVG, no external assets; print to PDF from the browser).",
    report_opts,
    "hydrorotor report examples/kaplan_45mw.json -o report.html",
    "0 written; 1 an analysis failed or the output could not be written; 2 bad input or "
    "command line (problem document on stdout)",
};

/* The positional arguments (want of them) and -o of cmd's argv; -1 when --help was printed
 * (exit 0), 2 after a usage error, 0 when they fit. */
static int
parse_args(const srv_cmd *cmd, int argc, char **argv, const char **pos, int want, const char **out)
{
    int n = 0;
    *out = NULL;
    for (int i = 1;;) {
        const char *v;
        char msg[160];
        int id = srv_opt_next(cmd, argc, argv, &i, &v, msg, sizeof msg);
        if (id == SRV_OPT_END)
            break;
        if (id == SRV_OPT_HELP) {
            srv_cmd_help(cmd, stdout);
            return -1;
        }
        if (id == SRV_OPT_ERROR)
            return srv_cmd_usage_error(cmd, msg);
        if (id == DESIGN_OUT)
            *out = v;
        else if (n < want)
            pos[n++] = v;
        else
            return srv_cmd_usage_error(cmd, "too many arguments");
    }
    if (n < want)
        return srv_cmd_usage_error(cmd, "an argument is missing");
    return 0;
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
    const srv_cmd *cmd = export ? &srv_cli_export_cmd : &srv_cli_import_cmd;
    const char *pos[2], *out;
    int st = parse_args(cmd, argc, argv, pos, 2, &out);
    if (st)
        return st < 0 ? 0 : st;
    if (strcmp(pos[0], "ross") != 0)
        return srv_cmd_usage_error(cmd, "the only format is ross");
    const char *in = pos[1];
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
    int st = parse_args(&srv_cli_report_cmd, argc, argv, &in, 1, &out);
    if (st)
        return st < 0 ? 0 : st;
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
