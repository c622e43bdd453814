/* server/admission.h — what one client may hold of the service, checked before the work is
 * done (issue 11, "one client can exhaust the service"):
 *  - open connections per client: past cfg.conns_per_client a request gets 429 with
 *    Retry-After; past twice that the connection is refused at accept (an idle socket never
 *    sends a request to answer), so no single address fills libmicrohttpd's table;
 *  - queued or running jobs per client: past cfg.jobs_per_client a POST of an analysis gets
 *    429 with Retry-After (the queue's own cap stays 503);
 *  - request bodies in flight: all bodies being read share cfg.body_budget bytes; a body
 *    that does not fit (declared or while streaming) gets 503 with Retry-After.
 * Connections are counted per remote address (srv_client_key: an idle socket has no token);
 * jobs per client by the request's token when it has one, else its address
 * (srv_req_job_client, server/srv.h).
 * All functions are thread-safe; a NULL srv_adm admits everything (tests, CLI). */
#ifndef SRV_ADMISSION_H
#define SRV_ADMISSION_H

#include <stddef.h>
#include <stdint.h>
#include <sys/socket.h>

#include "core/err.h"

#define SRV_CLIENT_KEY 64 /* bytes of a client key, with the NUL */

struct MHD_Connection;
typedef struct srv_adm srv_adm;

/* Caps of 0 mean "no cap". NULL + err on failure. */
srv_adm *
srv_adm_create(size_t conns_per_client, size_t jobs_per_client, size_t body_budget, core_err *err);
void srv_adm_destroy(srv_adm *a); /* NULL is fine */

/* The client a connection belongs to: its remote address ("127.0.0.1", "::1"). */
void srv_client_key(struct MHD_Connection *conn, char *key, size_t size);
void srv_client_key_addr(const struct sockaddr *addr, char *key, size_t size);

/* Connections: open/close pair per accepted connection; srv_adm_conn_accept says whether a
 * new connection from addr may be accepted at all (under twice the cap); srv_adm_conn_over
 * whether the client holds more than its cap (then its requests get 429). */
int srv_adm_conn_accept(srv_adm *a, const struct sockaddr *addr);
void srv_adm_conn_open(srv_adm *a, const char *key);
void srv_adm_conn_close(srv_adm *a, const char *key);
int srv_adm_conn_over(srv_adm *a, const char *key);

/* Jobs: srv_adm_job_admit takes a slot for key (0 when the client already holds its cap);
 * then exactly one of srv_adm_job_bind (the job was stored as job_id) or
 * srv_adm_job_unadmit (it was not). srv_adm_job_done(job_id) frees the slot once the job
 * reached a final state (unknown ids are ignored, so it may be called more than once). */
int srv_adm_job_admit(srv_adm *a, const char *key);
void srv_adm_job_bind(srv_adm *a, const char *key, int64_t job_id);
void srv_adm_job_unadmit(srv_adm *a, const char *key);
void srv_adm_job_done(srv_adm *a, int64_t job_id);

/* Bodies: take n bytes of the in-flight budget (1) or not (0); give back what was taken. */
int srv_adm_body_take(srv_adm *a, size_t n);
void srv_adm_body_give(srv_adm *a, size_t n);

/* ---- spooled bodies ------------------------------------------------------------------- */

/* A body past SRV_SPOOL_BYTES (only CSV uploads: JSON bodies stop at 8 MiB) is written to an
 * unlinked file beside the database instead of the heap, and mapped read-only for the
 * handler once complete: the text is page cache the kernel can drop, not process memory,
 * and a crash leaves no file behind. */
#define SRV_SPOOL_BYTES ((size_t)8 << 20)

typedef struct srv_spool {
    int fd; /* -1 until the first write */
    size_t len;
    char *map; /* after srv_spool_map */
} srv_spool;

/* Append n bytes (the file is made on the first call, in the directory of db_path). 0, or -1
 * when the file cannot be made or written (a full disk: the request fails, nothing else). */
int srv_spool_write(srv_spool *s, const char *db_path, const char *data, size_t n);
/* The whole body, NUL-terminated and read-only; NULL on failure. */
const char *srv_spool_map(srv_spool *s);
/* Unmap and close; fd -1 again. Fine on an unused spool. */
void srv_spool_close(srv_spool *s);

/* ---- hooks of server/http.c ------------------------------------------------------------ */
#include "server/srv.h"

/* Request heads: libmicrohttpd answers a head beyond its per-connection memory with its own
 * HTML page (414, 431), which no option replaces; http.c gives it SRV_HEAD_POOL bytes and
 * srv_adm_precheck refuses smaller limits first with problem documents (414 beyond
 * SRV_URI_MAX bytes of path and query, 431 beyond SRV_HEADERS_MAX bytes of header fields),
 * so only a head beyond the pool still gets the library's page. */
#define SRV_URI_MAX     8192
#define SRV_HEADERS_MAX 16384
#define SRV_HEAD_POOL   ((size_t)96 * 1024)

/* First call of a request, before any body is read (cl: its Content-Length header or NULL):
 * 414 / 431 for a head over the limits above, 429 when the client holds more connections than its
 * cap, 404 for an upload or analysis to a unit that does not exist, 503 when the declared body does
 * not fit the in-flight budget
 * (*taken gets what was taken, to give back when the request completes). Returns 1 with
 * resp filled when the request is refused, else 0. */
int srv_adm_precheck(srv_ctx *ctx,
                     srv_req *req,
                     struct MHD_Connection *conn,
                     const char *cl,
                     size_t *taken,
                     srv_resp *resp);
#endif
