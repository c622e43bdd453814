/* core/mem.c — allocation wrappers with optional fault injection (see core/mem.h). */
#include "core/mem.h"

#include <stdlib.h>

#ifdef CORE_FAULT_INJECTION
#include <stdatomic.h>
/* Test builds only: check-globals inspects the release library, which has none of this. */
static _Atomic long fault_countdown;
static _Atomic int fault_fired;

static int should_fail(void)
{
    long left = atomic_load(&fault_countdown);
    while (left > 0) {
        if (atomic_compare_exchange_weak(&fault_countdown, &left, left - 1)) {
            if (left == 1) {
                atomic_store(&fault_fired, 1);
                return 1;
            }
            return 0;
        }
    }
    return 0;
}

void core_fault_arm(long n)
{
    atomic_store(&fault_fired, 0);
    atomic_store(&fault_countdown, n);
}

int core_fault_hit(void)
{
    return atomic_load(&fault_fired);
}
#else
static int should_fail(void)
{
    return 0;
}

void core_fault_arm(long n)
{
    (void)n;
}

int core_fault_hit(void)
{
    return 0;
}
#endif

void *core_malloc(size_t n)
{
    if (should_fail())
        return NULL;
    return malloc(n ? n : 1);
}

void *core_calloc(size_t count, size_t size)
{
    if (should_fail())
        return NULL;
    if (count == 0 || size == 0)
        return calloc(1, 1);
    return calloc(count, size);
}

void *core_realloc(void *p, size_t n)
{
    if (should_fail())
        return NULL;
    return realloc(p, n ? n : 1);
}

void core_free(void *p)
{
    free(p);
}
