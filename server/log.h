/* server/log.h — one-line log records on stderr (access log and server messages). */
#ifndef SRV_LOG_H
#define SRV_LOG_H

#include <stddef.h>

/* Current time as RFC 3339 UTC with milliseconds ("2026-12-14T07:18:02.123Z") into buf
 * (at least 32 bytes). */
void srv_log_now_rfc3339(char *buf, size_t size);

/* Monotonic clock in milliseconds (for durations and rate limits). */
double srv_log_mono_ms(void);

/* One message line "TIME level message" on stderr; newlines in the message become spaces. */
void srv_log_msg(const char *level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* One access-log line: time, request id, method, path, status, body bytes, milliseconds. */
void srv_log_access(
    const char *req_id, const char *method, const char *path, int status, size_t bytes, double ms);

#endif
