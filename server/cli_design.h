/* server/cli_design.h — hydrorotor import ross / export ross (api/ross.h) and report
 * (api/analysis/design/design_report.h), issue 17. */
#ifndef SRV_CLI_DESIGN_H
#define SRV_CLI_DESIGN_H

/* hydrorotor import ross ROTOR.json [-o UNIT.json]   (argv[0] "import")
 * hydrorotor export ross UNIT.json [-o ROTOR.json]   (argv[0] "export")
 * The converted document on stdout (or in -o), the warnings[] array (elements and fields not
 * mapped) on stderr. Exit 0; 2 with the problem document on stdout for bad input or usage;
 * 1 when the output cannot be written. */
int srv_cli_ross(int argc, char **argv);

/* hydrorotor report UNIT.json [-o REPORT.html]   (argv[0] "report")
 * The design report (one self-contained HTML page) on stdout or in -o. Exit 0; 2 with the
 * problem document on stdout for bad input or usage; 1 when an analysis failed or the output
 * cannot be written. */
int srv_cli_report(int argc, char **argv);

/* their option tables, for --help (server/cli_opt.h) */
struct srv_cmd;
extern const struct srv_cmd srv_cli_import_cmd, srv_cli_export_cmd, srv_cli_report_cmd;

#endif
