/* server/quantities.c — one UDUNITS-2 system per process (see server/quantities.h). */
#include "server/quantities.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/plausible.h"

struct srv_units {
    ut_system *sys;
    pthread_mutex_t mu;
};

srv_units *srv_units_open(core_err *err)
{
    srv_units *u = calloc(1, sizeof *u);
    if (!u) {
        core_err_set(err, CORE_E_NOMEM, "units", "out of memory");
        return NULL;
    }
    /* the default handler prints every lookup miss of ut_parse to stderr */
    ut_set_error_message_handler(ut_ignore);
    u->sys = ut_read_xml(NULL);
    if (!u->sys || api_quantity_system_extend(u->sys) != CORE_OK) {
        core_err_set(err, SRV_E_IO, "units",
                     "cannot load the UDUNITS-2 unit database (ut_read_xml status %d; package "
                     "libudunits2-data, or set UDUNITS2_XML_PATH)",
                     (int)ut_get_status());
        srv_units_close(u);
        return NULL;
    }
    pthread_mutex_init(&u->mu, NULL);
    return u;
}

void srv_units_close(srv_units *u)
{
    if (!u)
        return;
    if (u->sys) {
        ut_free_system(u->sys);
        pthread_mutex_destroy(&u->mu);
    }
    free(u);
}

core_code srv_units_resolve(srv_units *u,
                            api_doc kind,
                            const char *body,
                            size_t len,
                            char **out,
                            size_t *out_len,
                            api_report *rep)
{
    if (!u)
        return api_quantity_resolve_text(NULL, kind, body, len, out, out_len, rep);
    pthread_mutex_lock(&u->mu);
    core_code rc = api_quantity_resolve_text(u->sys, kind, body, len, out, out_len, rep);
    pthread_mutex_unlock(&u->mu);
    return rc;
}

/* 1 when text has a JSON string that starts like a number ("1000 mm", "-2.5 kN"). */
static int has_quantity(const char *text, size_t len)
{
    for (size_t i = 0; i + 1 < len; i++)
        if (text[i] == '"' && ((text[i + 1] >= '0' && text[i + 1] <= '9') || text[i + 1] == '-' ||
                               text[i + 1] == '+' || text[i + 1] == '.'))
            return 1;
    return 0;
}

core_code srv_units_convert_text(api_doc kind, char **text, size_t *len, api_report *rep)
{
    if (!has_quantity(*text, *len))
        return CORE_OK;
    core_err err;
    core_err_clear(&err);
    srv_units *u = srv_units_open(&err);
    char *si = NULL;
    size_t si_len = 0;
    core_code rc = srv_units_resolve(u, kind, *text, *len, &si, &si_len, rep);
    srv_units_close(u);
    if (rc == CORE_OK && si) {
        char *copy = malloc(si_len + 1);
        if (!copy) {
            api_free(si);
            return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        }
        memcpy(copy, si, si_len + 1);
        free(*text);
        *text = copy;
        *len = si_len;
    }
    api_free(si);
    return rc;
}

size_t srv_units_print_warnings(const char *unit_json, size_t len)
{
    char *w = NULL;
    if (api_plausible_warnings_text(unit_json, len, NULL, 0, &w) != CORE_OK)
        fprintf(stderr, "hydrorotor: out of memory while checking plausibility\n");
    cJSON *arr = w ? cJSON_Parse(w) : NULL, *e;
    size_t n = 0;
    cJSON_ArrayForEach(e, arr)
    {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(e, "pointer");
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(e, "message");
        if (cJSON_IsString(p) && cJSON_IsString(m)) {
            fprintf(stderr, "hydrorotor: warning: %s: %s\n", p->valuestring, m->valuestring);
            n++;
        }
    }
    cJSON_Delete(arr);
    api_free(w);
    return n;
}
