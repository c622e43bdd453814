/* server/quantities.c — one UDUNITS-2 system per process (see server/quantities.h). */
#include "server/quantities.h"

#include <pthread.h>
#include <stdlib.h>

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
