/* server/cli_ross.h — hydrorotor import ross / export ross (issue 17; api/ross.h). */
#ifndef SRV_CLI_ROSS_H
#define SRV_CLI_ROSS_H

/* hydrorotor import ross ROTOR.json [-o UNIT.json]   (argv[0] "import")
 * hydrorotor export ross UNIT.json [-o ROTOR.json]   (argv[0] "export")
 * The converted document on stdout (or in -o), the warnings[] array (elements and fields not
 * mapped) on stderr. Exit 0; 2 with the problem document on stdout for bad input or usage;
 * 1 when the output cannot be written. */
int srv_cli_ross(int argc, char **argv);

#endif
