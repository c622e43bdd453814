/* core/mem.h — the allocation entry points of core and api.
 * Every heap allocation in core/ and api/ goes through these so that test builds
 * (-DCORE_FAULT_INJECTION) can make the Nth call fail (STYLE X4), as SQLite's
 * test_malloc.c does. Release builds compile to plain malloc/calloc/free. */
#ifndef CORE_MEM_H
#define CORE_MEM_H

#include <stddef.h>

/* Like malloc/calloc/realloc; NULL on failure (or on an injected fault). n == 0 returns a
 * unique non-NULL pointer (size 1) so callers need no special case. Caller frees with
 * core_free. */
void *core_malloc(size_t n);
void *core_calloc(size_t count, size_t size);
void *core_realloc(void *p, size_t n);
void core_free(void *p);

/* Fault injection (test builds only; no-ops in release): after core_fault_arm(n) the n-th
 * following allocation (1-based) fails, and every later one succeeds again.
 * core_fault_arm(0) disarms. core_fault_hit() tells whether the armed fault fired. */
void core_fault_arm(long n);
int core_fault_hit(void);

#endif
