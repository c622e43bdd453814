/* server/http.h — the libmicrohttpd daemon (STYLE T3, O5, H1). */
#ifndef SRV_HTTP_H
#define SRV_HTTP_H

#include "core/err.h"
#include "server/srv.h"

typedef struct srv_http srv_http;

/* Start listening on ctx->cfg.listen_host:port (port 0 = any free port) with an internal
 * polling thread pool of ctx->cfg.http_threads (epoll, or poll where epoll is missing).
 * NULL + err on failure. */
srv_http *srv_http_start(srv_ctx *ctx, core_err *err);
/* The bound port (the real one when 0 was asked for). */
unsigned srv_http_port(const srv_http *http);
/* Stop accepting, finish in-flight requests, join the HTTP threads, free. NULL is fine. */
void srv_http_stop(srv_http *http);

#endif
