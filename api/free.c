/* api/free.c — the one free function for strings returned by api/ (declared in api/job.h).
 * Every such string (results, SVG, CSV, problem documents) is core_malloc memory: cJSON's
 * printed text is copied into it, so fault injection covers it and callers never need to
 * know which allocator produced it. */
#include "api/job.h"
#include "core/mem.h"

void api_free(void *p)
{
    core_free(p);
}
