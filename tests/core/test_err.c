/* tests/core/test_err.c — first-error-wins recording and fault injection (core/err, core/mem). */
#include <string.h>

#include "core/err.h"
#include "core/mem.h"
#include "tests/t.h"

T_TEST(err_first_error_wins)
{
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(e.code, CORE_OK);
    T_CHECK_EQ(core_err_set(&e, CORE_E_DIM, "f", "n = %d", 3), CORE_E_DIM);
    T_CHECK_EQ(core_err_set(&e, CORE_E_NOMEM, "g", "later"), CORE_E_NOMEM);
    T_CHECK_EQ(e.code, CORE_E_DIM);
    T_CHECK_STR(e.where, "f");
    T_CHECK_STR(e.detail, "n = 3");
    T_CHECK_EQ(core_err_set(NULL, CORE_E_LIMIT, "h", "x"), CORE_E_LIMIT);
    T_CHECK_STR(core_code_name(CORE_E_SINGULAR), "CORE_E_SINGULAR");
    T_CHECK_STR(core_code_name(SRV_E_QUEUE_FULL), "SRV_E_QUEUE_FULL");
}

T_TEST(mem_fault_injection_fails_nth_call_only)
{
    core_fault_arm(2);
    void *a = core_malloc(8);
    void *b = core_malloc(8);
    void *c = core_malloc(8);
    T_CHECK(a != NULL);
    T_CHECK(b == NULL);
    T_CHECK(c != NULL);
    T_CHECK(core_fault_hit());
    core_fault_arm(0);
    core_free(a);
    core_free(c);
}
