/* server/cli_opt.c — parsing and help from the option tables of server/cli_opt.h. */
#include "server/cli_opt.h"

#include <string.h>

int srv_opt_next(const srv_cmd *cmd,
                 int argc,
                 char **argv,
                 int *i,
                 const char **value,
                 char *msg,
                 size_t msg_size)
{
    static const char end_of_options[] = "--";
    const char *a, *eq;
    size_t len;
    *value = NULL;
    if (*i >= argc)
        return SRV_OPT_END;
    a = argv[(*i)++];
    if (strcmp(a, end_of_options) == 0) {
        /* everything after "--" is positional: hand out the next one, if any */
        if (*i >= argc)
            return SRV_OPT_END;
        *value = argv[(*i)++];
        return SRV_OPT_POSITIONAL;
    }
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0)
        return SRV_OPT_HELP;
    if (a[0] != '-' || a[1] == '\0') {
        *value = a;
        return SRV_OPT_POSITIONAL;
    }
    eq = strchr(a, '=');
    len = eq ? (size_t)(eq - a) : strlen(a);
    for (const srv_opt *o = cmd->opts; o && o->name; o++) {
        if (strlen(o->name) != len || strncmp(o->name, a, len) != 0)
            continue;
        if (!o->arg) {
            if (eq) {
                snprintf(msg, msg_size, "%s takes no value", o->name);
                return SRV_OPT_ERROR;
            }
            return o->id;
        }
        if (eq) {
            *value = eq + 1;
        } else if (*i < argc) {
            *value = argv[(*i)++];
        } else {
            snprintf(msg, msg_size, "%s needs a value (%s)", o->name, o->arg);
            return SRV_OPT_ERROR;
        }
        return o->id;
    }
    snprintf(msg, msg_size, "unknown option '%.*s' for '%s'", (int)(len < 64 ? len : 64), a,
             cmd->name);
    return SRV_OPT_ERROR;
}

void srv_cmd_synopsis(const srv_cmd *cmd, FILE *f)
{
    fprintf(f, "hydrorotor %s%s%s%s\n", cmd->name, cmd->opts && cmd->opts->name ? " [OPTIONS]" : "",
            cmd->args[0] ? " " : "", cmd->args);
}

#define HELP_WIDTH 80 /* columns of the help text */
#define OPT_COLUMN 24 /* where option descriptions start */

/* Print text word-wrapped to HELP_WIDTH, every line indented by indent spaces except the
 * first, which starts at column col (the caller printed that much already). '\n' in text
 * starts a new line. */
static void wrapped(FILE *f, const char *text, int indent, int col)
{
    int first = 1;
    if (col < indent) {
        fprintf(f, "%*s", indent - col, "");
        col = indent;
    }
    while (*text) {
        size_t n = strcspn(text, " \n");
        if (!first && col + 1 + (int)n > HELP_WIDTH && col > indent) {
            fprintf(f, "\n%*s", indent, "");
            col = indent;
            first = 1;
        }
        if (!first) {
            fputc(' ', f);
            col++;
        }
        fprintf(f, "%.*s", (int)n, text);
        col += (int)n;
        first = 0;
        text += n;
        if (*text == '\n') {
            fprintf(f, "\n%*s", indent, "");
            col = indent;
            first = 1;
        }
        if (*text)
            text++;
    }
    fputc('\n', f);
}

void srv_cmd_help(const srv_cmd *cmd, FILE *f)
{
    fputs("usage: ", f);
    srv_cmd_synopsis(cmd, f);
    fputc('\n', f);
    wrapped(f, cmd->summary, 0, 0);
    if (cmd->about) {
        fputc('\n', f);
        wrapped(f, cmd->about, 0, 0);
    }
    fputs("\noptions:\n", f);
    for (const srv_opt *o = cmd->opts; o && o->name; o++) {
        int col = fprintf(f, "  %s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
        if (col > OPT_COLUMN - 2) {
            fputc('\n', f);
            col = 0;
        }
        wrapped(f, o->help, OPT_COLUMN, col);
    }
    wrapped(f, "show this help and exit 0", OPT_COLUMN, fprintf(f, "  -h, --help"));
    if (cmd->examples) {
        fputs("\nexamples:\n  ", f);
        for (const char *e = cmd->examples; *e; e++) {
            fputc(*e, f);
            if (*e == '\n')
                fputs("  ", f);
        }
        fputc('\n', f);
    }
    if (cmd->exit) {
        fputs("\nexit status:\n", f);
        wrapped(f, cmd->exit, 2, 0);
    }
}

int srv_cmd_usage_error(const srv_cmd *cmd, const char *msg)
{
    fprintf(stderr, "hydrorotor: %s\nusage: ", msg);
    srv_cmd_synopsis(cmd, stderr);
    fprintf(stderr, "(hydrorotor %s --help describes every option)\n", cmd->name);
    return 2;
}
