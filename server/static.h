/* server/static.h — the dashboard files of web/, served from a fixed allowlist built at
 * start-up (STYLE S1): only regular files directly in the directory whose names match
 * [A-Za-z0-9._-]+ (no leading dot), read into memory once; nothing else is reachable. */
#ifndef SRV_STATIC_H
#define SRV_STATIC_H

#include <stddef.h>

#include "core/err.h"

#define SRV_STATIC_MAX_FILES 64
#define SRV_STATIC_MAX_BYTES (16u * 1024u * 1024u) /* all files together */

typedef struct srv_static srv_static;

typedef struct srv_static_file {
    char name[128];
    const char *content_type;
    char *data;
    size_t len;
} srv_static_file;

/* Load the allowlist from dir. A missing dir gives an empty list (the API still works).
 * NULL + err only on OOM or when the files exceed the caps. */
srv_static *srv_static_load(const char *dir, core_err *err);
void srv_static_destroy(srv_static *st); /* NULL is fine */
/* The file called name, or NULL (borrowed; lives as long as st). */
const srv_static_file *srv_static_find(const srv_static *st, const char *name);
size_t srv_static_count(const srv_static *st);
/* Content-Type for a file name by its extension. */
const char *srv_static_content_type(const char *name);

#endif
