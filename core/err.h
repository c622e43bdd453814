/* core/err.h — the one error code enum and error struct of hydrorotor (STYLE E1–E3).
 * core produces only CORE_E_*; api and server add their own ranges. */
#ifndef CORE_ERR_H
#define CORE_ERR_H

#include <stddef.h>

typedef enum core_code {
    CORE_OK = 0,
    CORE_E_NOMEM,
    CORE_E_INVALID,
    CORE_E_DIM,
    CORE_E_LIMIT,
    CORE_E_SINGULAR,
    CORE_E_NOCONV,
    CORE_E_NONFINITE,
    CORE_E_CANCELLED,
    CORE_E_INTERNAL,
    API_E_SYNTAX = 100,
    API_E_SCHEMA,
    API_E_MEDIA_TYPE,
    API_E_TOO_LARGE,
    SRV_E_NOT_FOUND = 200,
    SRV_E_METHOD,
    SRV_E_CONFLICT,
    SRV_E_QUEUE_FULL,
    SRV_E_DB,
    SRV_E_IO,
    /* access control and HTTP preconditions (server/auth.h, server/conventions.h) */
    SRV_E_UNAUTHORIZED = 250, /* 401: no, unknown, expired or revoked token */
    SRV_E_FORBIDDEN,          /* 403: the token's role is too low */
    SRV_E_PRECONDITION,       /* 412 / 428: If-Match */
    SRV_E_NOT_ACCEPTABLE,     /* 406: Accept */
    SRV_E_RATE_LIMITED        /* 429: too many failures from one address */
} core_code;

/* The part of a unit an error is about (core_model_create's validation), so callers map it to
 * their own addressing (api/job.c: a JSON Pointer) without reading the prose. */
typedef enum core_part {
    CORE_PART_NONE = 0,
    CORE_PART_SECTIONS, /* the shaft's section list as a whole */
    CORE_PART_SECTION,  /* section `index` */
    CORE_PART_BODY,     /* rigid body `index` */
    CORE_PART_BEARING,  /* bearing `index` */
    CORE_PART_GENERATOR,
    CORE_PART_TURBINE,
    CORE_PART_DAMPING,
    CORE_PART_THEORY
} core_part;

typedef struct core_err {
    core_code code;   /* CORE_OK until the first error */
    char where[96];   /* api: JSON Pointer "/bearings/1/k/0/0"; core: function name */
    char detail[512]; /* one English sentence, safe to show a client (room for the list of
                         analysis types, api/analysis.c) */
    core_part part;   /* what the error is about (CORE_PART_NONE: not said) */
    size_t index;     /* which one, for SECTION, BODY, BEARING */
    int at_z;         /* 1: its axial position z is at fault */
} core_err;

/* Reset err to CORE_OK with empty strings. NULL is fine. */
void core_err_clear(core_err *err);

/* Record the first error only (later calls keep the first). err may be NULL. Returns code,
 * so "return core_err_set(err, CORE_E_DIM, __func__, "...");" reads naturally. */
core_code core_err_set(core_err *err, core_code code, const char *where, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Say what the recorded error is about (only when err holds an error whose part is not yet
 * set). err may be NULL. */
void core_err_at(core_err *err, core_part part, size_t index, int at_z);

/* Stable name of a code, e.g. "CORE_E_SINGULAR" (static storage). */
const char *core_code_name(core_code code);

#endif
