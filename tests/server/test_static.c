/* tests/server/test_static.c — the web/ allowlist (server/static.c, STYLE S1): only regular
 * files directly in the directory, named [A-Za-z0-9._-]+ without a leading dot. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "server/srv.h"
#include "server/static.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

T_TEST(srv_static_allowlist)
{
    char dir[] = "/tmp/hydrorotor-static-XXXXXX", p[256];
    srv_static *st;
    core_err err;
    T_CHECK(mkdtemp(dir) != NULL);
    snprintf(p, sizeof p, "%s/index.html", dir);
    T_CHECK_EQ(tc_write_file(p, "<!doctype html><title>x</title>"), 0);
    snprintf(p, sizeof p, "%s/app-2.js", dir);
    T_CHECK_EQ(tc_write_file(p, "export {};"), 0);
    snprintf(p, sizeof p, "%s/.env", dir);
    T_CHECK_EQ(tc_write_file(p, "SECRET=1"), 0);
    snprintf(p, sizeof p, "%s/we ird.css", dir);
    T_CHECK_EQ(tc_write_file(p, "a{}"), 0);
    snprintf(p, sizeof p, "%s/sub", dir);
    T_CHECK_EQ(mkdir(p, 0755), 0);
    snprintf(p, sizeof p, "%s/sub/inner.js", dir);
    T_CHECK_EQ(tc_write_file(p, "1"), 0);

    core_err_clear(&err);
    st = srv_static_load(dir, &err);
    T_CHECK(st != NULL);
    T_CHECK_EQ(srv_static_count(st), 2);
    const srv_static_file *f = srv_static_find(st, "index.html");
    T_CHECK(f != NULL && f->len == strlen("<!doctype html><title>x</title>"));
    T_CHECK(f && strstr(f->content_type, "text/html"));
    f = srv_static_find(st, "app-2.js");
    T_CHECK(f && strstr(f->content_type, "javascript"));
    T_CHECK(srv_static_find(st, ".env") == NULL);
    T_CHECK(srv_static_find(st, "we ird.css") == NULL);
    T_CHECK(srv_static_find(st, "sub") == NULL);
    T_CHECK(srv_static_find(st, "sub/inner.js") == NULL);
    T_CHECK(srv_static_find(st, "../index.html") == NULL);
    T_CHECK_STR(srv_static_content_type("plot.svg"), "image/svg+xml");
    T_CHECK_STR(srv_static_content_type("blob.bin"), "application/octet-stream");
    srv_static_destroy(st);
    /* a missing directory serves nothing but is no error */
    st = srv_static_load("/nonexistent/web", &err);
    T_CHECK(st != NULL);
    T_CHECK_EQ(srv_static_count(st), 0);
    srv_static_destroy(st);
    srv_static_destroy(NULL);
    snprintf(p, sizeof p, "rm -rf '%s'", dir);
    T_CHECK_EQ(system(p), 0);
}

T_TEST(srv_parse_id_strict)
{
    T_CHECK_EQ(srv_parse_id("17"), 17);
    T_CHECK_EQ(srv_parse_id("9223372036854775807"), 0); /* beyond the guard: refused */
    T_CHECK_EQ(srv_parse_id("922337203685477580"), 922337203685477580LL);
    T_CHECK_EQ(srv_parse_id("0"), 0);
    T_CHECK_EQ(srv_parse_id("007"), 0);
    T_CHECK_EQ(srv_parse_id("-3"), 0);
    T_CHECK_EQ(srv_parse_id("12a"), 0);
    T_CHECK_EQ(srv_parse_id(""), 0);
    T_CHECK_EQ(srv_parse_id(NULL), 0);
}
