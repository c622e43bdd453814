/* server/version.c — `hydrorotor --version`. Library versions are asked of the loaded
 * libraries at run time, not taken from the headers, so a binary run against other shared
 * libraries (a container's runtime stage, a distribution upgrade) reports what it runs with. */
#define _GNU_SOURCE /* dladdr: which shared object provides BLAS (glibc) */
#include "server/version.h"

#include <cjson/cJSON.h>
#include <dlfcn.h>
#include <fftw3.h>
#include <lapacke.h>
#include <microhttpd.h>
#include <sqlite3.h>
#include <stdlib.h>

#ifndef HYDROROTOR_GIT
#define HYDROROTOR_GIT "unknown"
#endif

/* BLAS's Fortran entry point, declared here only to ask dladdr where it lives. */
extern void dgemm_(void);

const char *srv_version_git(void)
{
    return HYDROROTOR_GIT[0] ? HYDROROTOR_GIT : "unknown";
}

void srv_version_print(FILE *f)
{
    lapack_int major = 0, minor = 0, patch = 0;
    Dl_info info;
    char *(*openblas_config)(void);
    void *sym;

    LAPACKE_ilaver(&major, &minor, &patch);
    fprintf(f, "hydrorotor %s (git %s)\n", SRV_VERSION, srv_version_git());
    fprintf(f, "  libmicrohttpd %s\n", MHD_get_version());
    fprintf(f, "  cJSON %s\n", cJSON_Version());
    fprintf(f, "  SQLite %s\n", sqlite3_libversion());
    fprintf(f, "  LAPACK %d.%d.%d\n", (int)major, (int)minor, (int)patch);
    /* libblas.so.3 is whichever implementation Debian's alternatives chose: OpenBLAS names
     * itself through openblas_get_config, the reference BLAS has no such call. */
    sym = dlsym(RTLD_DEFAULT, "openblas_get_config");
    *(void **)&openblas_config = sym;
    if (openblas_config)
        fprintf(f, "  BLAS %s", openblas_config());
    else
        fputs("  BLAS (reference or other, not OpenBLAS)", f);
    if (dladdr((void *)dgemm_, &info) && info.dli_fname) {
        /* resolve the alternatives' symlink to the implementation's own file */
        char *real = realpath(info.dli_fname, NULL);
        fprintf(f, " from %s", real ? real : info.dli_fname);
        free(real);
    }
    fputc('\n', f);
    fprintf(f, "  FFTW %s\n", fftw_version);
}
