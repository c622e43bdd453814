/* server/log.c — stderr log lines, each written with one fputs so lines from different
 * threads never interleave (stdio locks the stream per call). */
#include "server/log.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

void srv_log_now_rfc3339(char *buf, size_t size)
{
    struct timespec ts;
    struct tm tm;
    char base[24];
    clock_gettime(CLOCK_REALTIME, &ts);
    gmtime_r(&ts.tv_sec, &tm);
    strftime(base, sizeof base, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(buf, size, "%s.%03ldZ", base, ts.tv_nsec / 1000000L);
}

double srv_log_mono_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static void put_line(char *line)
{
    /* one record per line: a client-controlled path must not forge extra lines */
    for (char *p = line; *p; p++)
        if (*p == '\n' || *p == '\r')
            *p = ' ';
    size_t n = strlen(line);
    if (n + 1 < 1024) {
        line[n] = '\n';
        line[n + 1] = '\0';
    }
    fputs(line, stderr);
}

void srv_log_msg(const char *level, const char *fmt, ...)
{
    char now[32], msg[768], line[1024];
    va_list ap;
    srv_log_now_rfc3339(now, sizeof now);
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(line, sizeof line - 2, "%s %s %s", now, level, msg);
    put_line(line);
}

void srv_log_access(
    const char *req_id, const char *method, const char *path, int status, size_t bytes, double ms)
{
    char now[32], line[1024];
    srv_log_now_rfc3339(now, sizeof now);
    snprintf(line, sizeof line - 2, "%s access %s %s %.300s %d %zu %.1fms", now, req_id, method,
             path, status, bytes, ms);
    put_line(line);
}
