/* tests/core/test_banded_model.h — the refined example models of the banded tests
 * (tests/core/test_eig_banded.c, test_static_banded.c). */
#ifndef TESTS_CORE_TEST_BANDED_MODEL_H
#define TESTS_CORE_TEST_BANDED_MODEL_H

#include <math.h>
#include <stddef.h>

#include "core/fe.h"

/* The model of an example unit (rel: relative to tests/data) with every section's element
 * count times refine, or NULL; *geometry (may be NULL) tells whether a bearing is a geometry
 * bearing, whose coefficients api evaluates per job (api/job_bearing.c): its core model alone
 * has no bearing stiffness. Destroy with core_model_destroy. */
core_model *eb_model(const char *rel, size_t refine, int *geometry);

/* max |a_i| and max |a_i - b_i| over n entries. */
static inline double tb_max_abs(const double *a, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(a[i]));
    return m;
}
static inline double tb_max_diff(const double *a, const double *b, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

#endif
