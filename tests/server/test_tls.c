/* tests/server/test_tls.c — HTTPS with the real binary and curl (issue 11): a throw-away
 * certificate made here with openssl (or GnuTLS certtool), TLS 1.2 and 1.3 served, TLS 1.1
 * refused, Strict-Transport-Security on the replies, a Bearer token over TLS, and a
 * world-readable key refused at start. The binary is HYDROROTOR_BIN. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "tests/server/auth_client.h"
#include "tests/t.h"

/* Make cert.pem / key.pem for 127.0.0.1 in dir; 0 on success. */
static int make_cert(const char *dir)
{
    char cmd[1600];
    if (system("command -v openssl >/dev/null 2>&1") == 0) {
        snprintf(cmd, sizeof cmd,
                 "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes "
                 "-keyout '%s/key.pem' -out '%s/cert.pem' -days 2 -subj /CN=127.0.0.1 "
                 "-addext subjectAltName=IP:127.0.0.1 >/dev/null 2>&1",
                 dir, dir);
        return system(cmd);
    }
    if (system("command -v certtool >/dev/null 2>&1") == 0) {
        snprintf(cmd, sizeof cmd,
                 "cd '%s' && printf 'cn = 127.0.0.1\\nip_address = 127.0.0.1\\nexpiration_days = "
                 "2\\ntls_www_server\\n' >tmpl && certtool --generate-privkey --ecc --outfile "
                 "key.pem >/dev/null 2>&1 && certtool --generate-self-signed --load-privkey "
                 "key.pem --template tmpl --outfile cert.pem >/dev/null 2>&1",
                 dir);
        return system(cmd);
    }
    return -1;
}

/* curl -s with args against https://127.0.0.1:port/path; headers+body into dir/out; curl's
 * exit status. */
static int curl_tls(const tc_server *s, const char *args, const char *path)
{
    char cmd[1600];
    snprintf(cmd, sizeof cmd,
             "curl -s --max-time 30 --cacert '%s/cert.pem' %s -D '%s/head' -o '%s/body' "
             "'https://127.0.0.1:%u%s'",
             s->dir, args, s->dir, s->dir, s->port, path);
    return system(cmd);
}

/* 1 when dir/name contains text. */
static int file_has(const char *dir, const char *name, const char *text)
{
    char path[400], buf[8192];
    size_t n = 0;
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (!(f = fopen(path, "r")))
        return 0;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strstr(buf, text) != NULL;
}

/* openssl s_client with TLS 1.1 forced (SECLEVEL=0 so the client itself allows it) against
 * port: 1 when the handshake settled on TLS 1.1. */
static int s_client_tls11(const char *dir, unsigned port)
{
    char cmd[800];
    snprintf(cmd, sizeof cmd,
             "echo | timeout 20 openssl s_client -connect 127.0.0.1:%u -tls1_1 -cipher "
             "'DEFAULT:@SECLEVEL=0' >'%s/s_client' 2>&1",
             port, dir);
    if (system(cmd) < 0)
        return 0;
    /* a refused handshake still prints the protocol tried, with no cipher */
    return file_has(dir, "s_client", "Protocol  : TLSv1.1") &&
           !file_has(dir, "s_client", "Cipher is (NONE)");
}

/* Our server refuses TLS 1.1 to a client that can speak it: the same client succeeds with
 * openssl's own server offering TLS 1.1 (the control). Needs openssl; skipped without. */
static void tls11_refused(const tc_server *s)
{
    char cmd[1200], line[256];
    unsigned port = 0;
    long pid = 0;
    FILE *f;
    if (system("command -v openssl >/dev/null 2>&1") != 0) {
        printf("tls: no openssl client; TLS 1.1 refusal checked with curl only\n");
        return;
    }
    snprintf(cmd, sizeof cmd,
             "openssl s_server -accept 127.0.0.1:0 -cert '%s/cert.pem' -key '%s/key.pem' -tls1_1 "
             "-cipher 'DEFAULT:@SECLEVEL=0' -www >'%s/s_server' 2>&1 & echo $! >'%s/s_server.pid'",
             s->dir, s->dir, s->dir, s->dir);
    T_CHECK_EQ(system(cmd), 0);
    for (int i = 0; i < 100 && !port; i++) {
        snprintf(cmd, sizeof cmd, "%s/s_server", s->dir);
        if ((f = fopen(cmd, "r")) != NULL) {
            while (fgets(line, sizeof line, f))
                if (strncmp(line, "ACCEPT 127.0.0.1:", 17) == 0)
                    port = (unsigned)atoi(line + 17);
            fclose(f);
        }
        if (!port)
            system("sleep 0.1");
    }
    T_CHECK(port > 0);
    T_CHECK(port > 0 && s_client_tls11(s->dir, port)); /* the control */
    T_CHECK(!s_client_tls11(s->dir, s->port));         /* ours */
    snprintf(cmd, sizeof cmd, "%s/s_server.pid", s->dir);
    if ((f = fopen(cmd, "r")) != NULL) {
        if (fscanf(f, "%ld", &pid) == 1 && pid > 0) {
            snprintf(cmd, sizeof cmd, "kill %ld 2>/dev/null", pid);
            if (system(cmd) != 0)
                printf("tls: the control server %ld was gone already\n", pid);
        }
        fclose(f);
    }
}

T_TEST(tls_https_with_generated_certificate)
{
    tc_server s;
    char cert[400], key[400], tok[128], auth[256];
    T_CHECK(tc_server_init(&s) == 0);
    if (make_cert(s.dir) != 0) {
        printf("tls: neither openssl nor certtool can make a certificate here\n");
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    snprintf(cert, sizeof cert, "%s/cert.pem", s.dir);
    snprintf(key, sizeof key, "%s/key.pem", s.dir);
    const char *extra[] = {"--tls-cert", cert, "--tls-key", key, NULL};

    /* a key every user can read is refused, with the reason */
    T_CHECK_EQ(chmod(key, 0644), 0);
    T_CHECK(tc_server_start(&s, extra) != 0);
    T_CHECK(file_has(s.dir, "server.log", "readable by every user"));
    T_CHECK_EQ(chmod(key, 0600), 0);
    if (tc_server_start(&s, extra) != 0) {
        tc_server_dump_log(&s);
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    T_CHECK_EQ(curl_tls(&s, "", "/healthz"), 0);
    T_CHECK(file_has(s.dir, "body", "\"status\":\"ok\""));
    T_CHECK(file_has(s.dir, "head", "Strict-Transport-Security: max-age=31536000"));
    T_CHECK_EQ(curl_tls(&s, "--tlsv1.2 --tls-max 1.2", "/healthz"), 0);
    T_CHECK(file_has(s.dir, "head", "HTTP/1.1 200"));
    T_CHECK_EQ(curl_tls(&s, "--tlsv1.3", "/healthz"), 0);
    /* TLS 1.1 and older: no handshake */
    T_CHECK(curl_tls(&s, "--tlsv1.0 --tls-max 1.1", "/healthz") != 0);
    tls11_refused(&s);
    /* the certificate is checked: without the CA file curl refuses it */
    {
        char cmd[600];
        snprintf(cmd, sizeof cmd, "curl -s --max-time 30 -o /dev/null https://127.0.0.1:%u/healthz",
                 s.port);
        T_CHECK(system(cmd) != 0);
    }
    /* plain HTTP to the TLS port gets no reply */
    T_CHECK(ta_status(s.port, "GET", "/healthz", NULL, NULL) != 200);
    /* the API with a token, over TLS */
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "tls", NULL, tok, sizeof tok), 0);
    T_CHECK_EQ(curl_tls(&s, "", "/api/v1/units"), 0);
    T_CHECK(file_has(s.dir, "head", "HTTP/1.1 401"));
    snprintf(auth, sizeof auth, "-H 'Authorization: Bearer %s'", tok);
    T_CHECK_EQ(curl_tls(&s, auth, "/api/v1/units"), 0);
    T_CHECK(file_has(s.dir, "head", "HTTP/1.1 200"));
    T_CHECK(file_has(s.dir, "body", "\"units\":[]"));
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
}
