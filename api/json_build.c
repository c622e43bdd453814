/* api/json_build.c — cJSON builder with one sticky error (see api/json_build.h). */
#include "api/json_build.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem.h"

void api_jb_nomem(api_jb *b)
{
    if (b->rc == CORE_OK)
        b->rc = core_err_set(b->err, CORE_E_NOMEM, "result", "out of memory writing the result");
}

int api_jb_finite_ok(api_jb *b, double v, const char *key)
{
    if (isfinite(v))
        return 1;
    if (b->rc == CORE_OK)
        b->rc = core_err_set(b->err, CORE_E_NONFINITE, "result",
                             "the computed %s of %s is not a finite number", key,
                             b->ctx[0] ? b->ctx : "the result");
    return 0;
}

void api_jb_num(api_jb *b, cJSON *obj, const char *key, double v)
{
    if (b->rc || !obj || !api_jb_finite_ok(b, v, key))
        return;
    if (!cJSON_AddNumberToObject(obj, key, v))
        api_jb_nomem(b);
}

void api_jb_str(api_jb *b, cJSON *obj, const char *key, const char *s)
{
    if (b->rc || !obj)
        return;
    if (!cJSON_AddStringToObject(obj, key, s))
        api_jb_nomem(b);
}

void api_jb_bool(api_jb *b, cJSON *obj, const char *key, int v)
{
    if (b->rc || !obj)
        return;
    if (!cJSON_AddBoolToObject(obj, key, v ? 1 : 0))
        api_jb_nomem(b);
}

void api_jb_null(api_jb *b, cJSON *obj, const char *key)
{
    if (b->rc || !obj)
        return;
    if (!cJSON_AddNullToObject(obj, key))
        api_jb_nomem(b);
}

cJSON *api_jb_arr(api_jb *b, cJSON *obj, const char *key)
{
    if (b->rc || !obj)
        return NULL;
    cJSON *a = cJSON_AddArrayToObject(obj, key);
    if (!a)
        api_jb_nomem(b);
    return a;
}

cJSON *api_jb_sub(api_jb *b, cJSON *obj, const char *key)
{
    if (b->rc || !obj)
        return NULL;
    cJSON *o = cJSON_AddObjectToObject(obj, key);
    if (!o)
        api_jb_nomem(b);
    return o;
}

cJSON *api_jb_push(api_jb *b, cJSON *a, cJSON *item)
{
    if (b->rc || !a || !item) {
        cJSON_Delete(item);
        if (!item)
            api_jb_nomem(b);
        return NULL;
    }
    if (!cJSON_AddItemToArray(a, item)) {
        cJSON_Delete(item);
        api_jb_nomem(b);
        return NULL;
    }
    return item;
}

cJSON *api_jb_push_obj(api_jb *b, cJSON *a)
{
    if (b->rc || !a)
        return NULL;
    return api_jb_push(b, a, cJSON_CreateObject());
}

core_code api_jb_finish(api_jb *b, cJSON *root, char **json)
{
    *json = NULL;
    if (b->rc != CORE_OK) {
        cJSON_Delete(root);
        return b->rc;
    }
    b->rc = api_json_print_take(root, json, "result", b->err);
    return b->rc;
}

core_code api_jb_take(api_jb *b, cJSON *root, cJSON **out)
{
    *out = NULL;
    if (b->rc == CORE_OK && !root)
        b->rc = core_err_set(b->err, CORE_E_NOMEM, "result", "out of memory writing the result");
    if (b->rc != CORE_OK) {
        cJSON_Delete(root);
        return b->rc;
    }
    *out = root;
    return CORE_OK;
}

double api_json_printed(double x)
{
    cJSON *n = cJSON_CreateNumber(x);
    char *t = n ? cJSON_PrintUnformatted(n) : NULL;
    double v = t ? strtod(t, NULL) : NAN;
    cJSON_free(t);
    cJSON_Delete(n);
    return v;
}

/* Depth-first: 1 with the pointer of the first non-finite number in ptr (n bytes). */
static int first_nonfinite(const cJSON *item, char *ptr, size_t len, size_t n)
{
    if (cJSON_IsNumber(item))
        return !isfinite(item->valuedouble);
    size_t i = 0;
    for (const cJSON *c = item ? item->child : NULL; c; c = c->next, i++) {
        int w = cJSON_IsObject(item)
                    ? snprintf(ptr + len, n - len, "/%s", c->string ? c->string : "")
                    : snprintf(ptr + len, n - len, "/%zu", i);
        size_t l2 = w < 0 ? len : len + (size_t)w < n ? len + (size_t)w : n - 1;
        if (first_nonfinite(c, ptr, l2, n))
            return 1;
        ptr[len] = '\0';
    }
    return 0;
}

core_code api_json_check_finite(const cJSON *root, core_err *err)
{
    char ptr[96] = "";
    if (!first_nonfinite(root, ptr, 0, sizeof ptr))
        return CORE_OK;
    return core_err_set(err, CORE_E_NONFINITE, ptr,
                        "the result member %s is not a finite number (STYLE M4: a result is "
                        "never printed with a silent null)",
                        ptr[0] ? ptr : "(the document)");
}

core_code api_json_print(const cJSON *root, char **json, const char *where, core_err *err)
{
    *json = NULL;
    char *text = root ? cJSON_PrintUnformatted(root) : NULL;
    if (!text)
        return core_err_set(err, CORE_E_NOMEM, where, "out of memory writing the result");
    size_t n = strlen(text);
    *json = core_malloc(n + 1);
    if (*json)
        memcpy(*json, text, n + 1);
    cJSON_free(text);
    return *json ? CORE_OK
                 : core_err_set(err, CORE_E_NOMEM, where, "out of memory writing the result");
}

core_code api_json_print_take(cJSON *root, char **json, const char *where, core_err *err)
{
    core_code rc = api_json_print(root, json, where, err);
    cJSON_Delete(root);
    return rc;
}
