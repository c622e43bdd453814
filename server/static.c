/* server/static.c — the web/ allowlist, read once at start-up. */
#include "server/static.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

struct srv_static {
    size_t n, total;
    srv_static_file files[SRV_STATIC_MAX_FILES];
};

static int name_ok(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= sizeof((srv_static_file *)0)->name || s[0] == '.')
        return 0;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
              c == '.' || c == '_' || c == '-'))
            return 0;
    }
    return 1;
}

const char *srv_static_content_type(const char *name)
{
    static const struct {
        const char *ext, *type;
    } map[] = {
        {".html", "text/html; charset=utf-8"},
        {".js", "text/javascript; charset=utf-8"},
        {".mjs", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},
        {".svg", "image/svg+xml"},
        {".json", "application/json"},
        {".png", "image/png"},
        {".ico", "image/x-icon"},
        {".txt", "text/plain; charset=utf-8"},
        {".webmanifest", "application/manifest+json"},
    };
    const char *dot = strrchr(name, '.');
    if (dot)
        for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
            if (strcmp(dot, map[i].ext) == 0)
                return map[i].type;
    return "application/octet-stream";
}

static int load_one(srv_static *st, const char *dir, const char *name, core_err *err)
{
    char path[4096];
    struct stat sb;
    FILE *f = NULL;
    srv_static_file *file;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode))
        return 0; /* subdirectories and specials are not served */
    if (st->n == SRV_STATIC_MAX_FILES || st->total + (size_t)sb.st_size > SRV_STATIC_MAX_BYTES) {
        core_err_set(err, CORE_E_LIMIT, "srv_static_load", "too many or too large files in %s",
                     dir);
        return -1;
    }
    file = &st->files[st->n];
    snprintf(file->name, sizeof file->name, "%s", name);
    file->content_type = srv_static_content_type(name);
    file->len = (size_t)sb.st_size;
    file->data = malloc(file->len + 1);
    if (!file->data) {
        core_err_set(err, CORE_E_NOMEM, "srv_static_load", "out of memory");
        return -1;
    }
    f = fopen(path, "rb");
    if (!f || fread(file->data, 1, file->len, f) != file->len) {
        if (f)
            fclose(f);
        free(file->data);
        file->data = NULL;
        return 0; /* unreadable: skip it */
    }
    fclose(f);
    file->data[file->len] = '\0';
    st->total += file->len;
    st->n++;
    return 0;
}

srv_static *srv_static_load(const char *dir, core_err *err)
{
    srv_static *st = calloc(1, sizeof *st);
    DIR *d;
    struct dirent *de;
    if (!st) {
        core_err_set(err, CORE_E_NOMEM, "srv_static_load", "out of memory");
        return NULL;
    }
    d = dir && dir[0] ? opendir(dir) : NULL;
    if (!d)
        return st;
    while ((de = readdir(d)) != NULL) {
        if (!name_ok(de->d_name))
            continue;
        if (load_one(st, dir, de->d_name, err) < 0) {
            closedir(d);
            srv_static_destroy(st);
            return NULL;
        }
    }
    closedir(d);
    return st;
}

void srv_static_destroy(srv_static *st)
{
    if (!st)
        return;
    for (size_t i = 0; i < st->n; i++)
        free(st->files[i].data);
    free(st);
}

const srv_static_file *srv_static_find(const srv_static *st, const char *name)
{
    if (!st || !name)
        return NULL;
    for (size_t i = 0; i < st->n; i++)
        if (strcmp(st->files[i].name, name) == 0)
            return &st->files[i];
    return NULL;
}

size_t srv_static_count(const srv_static *st)
{
    return st ? st->n : 0;
}
