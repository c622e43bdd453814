/* server/cli_opt.h — the command line's option tables: one srv_cmd per subcommand lists its
 * options with their argument name and help text, so `--help` and the parser read the same
 * table and cannot disagree. Adding an option is one row in its command's table plus one
 * case where the command handles the option's id. */
#ifndef SRV_CLI_OPT_H
#define SRV_CLI_OPT_H

#include <stdio.h>

/* A number macro as a string literal, so that a help text quotes the one definition of a
 * default or limit: "1.." SRV_STR(THREADS_LIMIT). */
#define SRV_STR_(x) #x
#define SRV_STR(x)  SRV_STR_(x)

typedef struct srv_opt {
    int id;           /* the command's own code for the option (> 0) */
    const char *name; /* "--db" */
    const char *arg;  /* metavariable ("PATH"), NULL for a flag without a value */
    const char *help; /* what it does and its default; may contain '\n' for more lines */
} srv_opt;

typedef struct srv_cmd {
    const char *name;     /* "serve" */
    const char *args;     /* positional arguments for the synopsis ("UNIT.json"), "" if none */
    const char *summary;  /* one line for `hydrorotor --help` */
    const char *about;    /* a paragraph (may be NULL) */
    const srv_opt *opts;  /* table ended by a row with name NULL */
    const char *examples; /* lines of example commands */
    const char *exit;     /* the exit statuses */
} srv_cmd;

enum {
    SRV_OPT_END = 0,         /* no arguments left */
    SRV_OPT_POSITIONAL = -1, /* *value is a positional argument */
    SRV_OPT_HELP = -2,       /* --help or -h */
    SRV_OPT_ERROR = -3       /* msg says what is wrong */
};

/* Next argument of argv (argv[0] is the subcommand's name; *i starts at 1 and is advanced).
 * Returns an option's id with *value its argument (NULL for a flag), SRV_OPT_POSITIONAL,
 * SRV_OPT_HELP, SRV_OPT_END, or SRV_OPT_ERROR with a sentence in msg (unknown option, missing
 * value). Accepts "--name value" and "--name=value"; "--" ends the options. */
int srv_opt_next(const srv_cmd *cmd,
                 int argc,
                 char **argv,
                 int *i,
                 const char **value,
                 char *msg,
                 size_t msg_size);

/* The full help of cmd (synopsis, about, every option, examples, exit statuses) on f. */
void srv_cmd_help(const srv_cmd *cmd, FILE *f);

/* "hydrorotor: MSG", the synopsis and a pointer to --help on stderr; returns 2 (usage). */
int srv_cmd_usage_error(const srv_cmd *cmd, const char *msg);

/* The synopsis line ("hydrorotor serve [OPTIONS]") on f. */
void srv_cmd_synopsis(const srv_cmd *cmd, FILE *f);

#endif
