/* tests/server/http_client.h — a tiny blocking HTTP/1.1 client over loopback for the server
 * tests (STYLE X5), plus helpers to run the real binary. One request per connection
 * (Connection: close); the response is read to EOF. */
#ifndef TESTS_SERVER_HTTP_CLIENT_H
#define TESTS_SERVER_HTTP_CLIENT_H

#include <stddef.h>
#include <sys/types.h>

typedef struct tc_resp {
    int status; /* 0 when no response could be read */
    char *head; /* status line and headers, NUL-terminated (malloc'd) */
    char *body; /* NUL-terminated (malloc'd) */
    size_t len; /* body bytes */
} tc_resp;

/* method path with an optional body (content_type NULL = no Content-Type header).
 * Returns 0 when a response was read. */
int tc_request(unsigned port,
               const char *method,
               const char *path,
               const char *content_type,
               const char *body,
               size_t len,
               tc_resp *out);
/* Shorthands: GET, and a JSON body. */
int tc_get(unsigned port, const char *path, tc_resp *out);
int tc_json(unsigned port, const char *method, const char *path, const char *json, tc_resp *out);
/* Send raw bytes (a whole request, possibly malformed or huge) and read the reply. */
int tc_raw(unsigned port, const char *raw, size_t len, tc_resp *out);
/* Send head, then body_len bytes of filler in pieces, then read the reply (413 tests). */
int tc_raw_stream(unsigned port, const char *head, size_t body_len, int chunked, tc_resp *out);
/* Header value (case-insensitive name) copied into buf; NULL when absent. */
const char *tc_header(const tc_resp *r, const char *name, char *buf, size_t size);
void tc_resp_fini(tc_resp *r);

/* A server process started from HYDROROTOR_BIN (default build/asan/hydrorotor). */
typedef struct tc_server {
    pid_t pid;
    unsigned port;
    char dir[256]; /* temp dir: db, log, port file */
    char db[320];
    char log[320];
} tc_server;

/* The engine the server tests run on (issue 14): SQLite files by default; with TC_PG_ENV set
 * to a PostgreSQL URL (tests/server/test_http_pg.c sets it for a throw-away cluster,
 * tests/server/pg_cluster.h) every tc_server_init makes a fresh database there and
 * tc_server.db is its URL, so the same assertions run on both engines. */
#define TC_PG_ENV "HYDROROTOR_TEST_PG"
/* The cluster's URL when the tests run on PostgreSQL, else NULL. */
const char *tc_engine_pg(void);
/* 1 (printing "SKIPPED on PostgreSQL: test ...") when the tests run on PostgreSQL: for the
 * few tests that open the SQLite file behind the server. */
int tc_sqlite_only(const char *test);
/* CREATE DATABASE hrt_PID_N on the TC_PG_ENV cluster; out gets its URL. 0 on success. */
int tc_pg_fresh_db(char *out, size_t size);

/* Make a fresh temp dir for a server (tc_server.dir/db/log filled; on PostgreSQL db is a
 * new database's URL). 0 on success. */
int tc_server_init(tc_server *s);
/* Start `hydrorotor serve --db DB --listen 127.0.0.1:0 --port-file ... extra...` (extra is a
 * NULL-terminated list, may be NULL); waits for the port. 0 on success. */
int tc_server_start(tc_server *s, const char *const *extra);
/* SIGTERM and wait; returns the exit status (or -1). */
int tc_server_stop(tc_server *s);
/* SIGKILL and reap. */
void tc_server_kill(tc_server *s);
/* Print the server's log to stdout (on failures). */
void tc_server_dump_log(const tc_server *s);
/* Remove the temp dir. */
void tc_server_cleanup(tc_server *s);

/* Path of the binary under test. */
const char *tc_bin(void);
/* Run the binary with args (NULL-terminated, without argv[0]); stdout captured into *out
 * (malloc'd). Returns the exit status, -1 on failure to run. */
int tc_run(const char *const *args, char **out, size_t *out_len);

/* Write text to path; 0 on success. */
int tc_write_file(const char *path, const char *text);

#endif
