/* tests/t.h — the project's small test runner (STYLE X1).
 * A test is `T_TEST(module_name) { ... }` in any tests/<layer>/test_*.c; the Makefile collects
 * every T_TEST into the runner's table (tests/gen_table.sh), so no shared file is edited to
 * add one. Test names must be unique across the tree: prefix them with the module. */
#ifndef TESTS_T_H
#define TESTS_T_H

#include <math.h>
#include <stddef.h>

#define T_TEST(name)                                                                               \
    void t_##name(void);                                                                           \
    void t_##name(void)

/* Recorded by the runner; tests/run.c owns the counters. */
void t_fail(const char *file, int line, const char *expr, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
void t_pass(void);

#define T_CHECK(expr)                                                                              \
    do {                                                                                           \
        if (expr)                                                                                  \
            t_pass();                                                                              \
        else                                                                                       \
            t_fail(__FILE__, __LINE__, #expr, "false");                                            \
    } while (0)

/* |got - want| <= atol */
#define T_CHECK_ABS(got, want, atol)                                                               \
    do {                                                                                           \
        double t_g_ = (double)(got), t_w_ = (double)(want), t_a_ = (double)(atol);                 \
        if (t_check_abs(t_g_, t_w_, t_a_))                                                         \
            t_pass();                                                                              \
        else                                                                                       \
            t_fail(__FILE__, __LINE__, #got, "got %.17g want %.17g (atol %g)", t_g_, t_w_, t_a_);  \
    } while (0)

/* |got - want| <= rtol |want| (want == 0: |got| <= rtol); NaN-aware: NaN == NaN passes,
 * NaN against a number fails (as GSL's gsl_test_rel). */
#define T_CHECK_REL(got, want, rtol)                                                               \
    do {                                                                                           \
        double t_g_ = (double)(got), t_w_ = (double)(want), t_r_ = (double)(rtol);                 \
        if (t_check_rel(t_g_, t_w_, t_r_))                                                         \
            t_pass();                                                                              \
        else                                                                                       \
            t_fail(__FILE__, __LINE__, #got, "got %.17g want %.17g (rtol %g, rel err %.3g)", t_g_, \
                   t_w_, t_r_, t_w_ != 0 ? fabs(t_g_ - t_w_) / fabs(t_w_) : fabs(t_g_));           \
    } while (0)

/* Integer / code equality. */
#define T_CHECK_EQ(got, want)                                                                      \
    do {                                                                                           \
        long long t_g_ = (long long)(got), t_w_ = (long long)(want);                               \
        if (t_g_ == t_w_)                                                                          \
            t_pass();                                                                              \
        else                                                                                       \
            t_fail(__FILE__, __LINE__, #got, "got %lld want %lld", t_g_, t_w_);                    \
    } while (0)

/* String equality (NULL-safe). */
#define T_CHECK_STR(got, want)                                                                     \
    do {                                                                                           \
        const char *t_g_ = (got), *t_w_ = (want);                                                  \
        if (t_check_str(t_g_, t_w_))                                                               \
            t_pass();                                                                              \
        else                                                                                       \
            t_fail(__FILE__, __LINE__, #got, "got \"%s\" want \"%s\"", t_g_ ? t_g_ : "(null)",     \
                   t_w_ ? t_w_ : "(null)");                                                        \
    } while (0)

int t_check_abs(double got, double want, double atol);
int t_check_rel(double got, double want, double rtol);
int t_check_str(const char *got, const char *want);

/* Directory of the source tree (for tests/data, examples), from the runner's -C or cwd. */
const char *t_srcdir(void);

#endif
