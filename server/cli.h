/* server/cli.h — the computing subcommands of the one binary (docs/API.md "Command line"). */
#ifndef SRV_CLI_H
#define SRV_CLI_H

#include "server/cli_opt.h"

/* The option tables and help texts of the two subcommands (server/cli_opt.h). */
extern const srv_cmd srv_cli_analyze_cmd;
extern const srv_cmd srv_cli_validate_cmd;

/* hydrorotor analyze UNIT.json REQUEST.json [-o RESULT.json] [--svg DIR] [--chunks N]
 * Exit 0 with the result JSON on stdout (or in -o); 2 with the problem document on stdout for
 * bad input or usage; 1 when the analysis failed numerically or a file could not be written.
 * argv[0] is "analyze". --help prints the command's help on stdout and exits 0. */
int srv_cli_analyze(int argc, char **argv);

/* hydrorotor validate UNIT.json — exit 0, or the problem document on stdout and exit 2. */
int srv_cli_validate(int argc, char **argv);

/* Read a whole file of at most max bytes (malloc'd, NUL-terminated; caller frees).
 * CORE_OK, SRV_E_IO, API_E_TOO_LARGE or CORE_E_NOMEM. */
#include <stddef.h>

#include "core/err.h"
core_code srv_cli_read_file(const char *path, size_t max, char **out, size_t *len, core_err *err);

#endif
