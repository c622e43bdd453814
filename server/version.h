/* server/version.h — the program's version and what `hydrorotor --version` prints. */
#ifndef SRV_VERSION_H
#define SRV_VERSION_H

#include <stdio.h>

/* The release number; the same as info.version of api/openapi.yaml (a test checks it). */
#define SRV_VERSION "1.0.0"

/* `git describe --always --dirty` of the tree this binary was built from, baked in by the
 * Makefile (HYDROROTOR_GIT); "unknown" when built outside a git checkout. */
const char *srv_version_git(void);

/* "hydrorotor 1.0.0 (git DESCRIBE)" and one line per library with the version the running
 * process actually loaded (libmicrohttpd, cJSON, SQLite, LAPACK, BLAS, FFTW). */
void srv_version_print(FILE *f);

#endif
