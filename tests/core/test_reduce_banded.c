/* tests/core/test_reduce_banded.c — Guyan and (iterated) IRS on band storage
 * (core_reduce_compute_model, issue 12) against the dense reduction of the assembled matrices
 * (T, M_R, K_R and the reduced C, G within 1e-10), the automatic choice between them at
 * CORE_REDUCE_DENSE_MAX_DOF (bit for bit the one or the other), and a 1500-element Guyan reduction
 * to the body and turbine nodes, whose K_R is exact static condensation and so equals the 5-element
 * mesh's (the shaft elements are nodally exact in statics). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fe.h"
#include "core/reduce.h"
#include "tests/core/test_banded_model.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* max |a - b| / max |b| */
static double rb_rel_diff(const double *a, const double *b, size_t n)
{
    double m = tb_max_diff(a, b, n), s = tb_max_abs(b, n);
    return s > 0 ? m / s : m;
}

/* Dense against banded reduction of model at spin w (default masters); returns 1 if compared. */
static int rb_compare(const core_model *model, double w, core_reduce_method meth, int it)
{
    size_t n = core_model_n_dof(model);
    unsigned char *mask = malloc(n);
    double *M = malloc(n * n * sizeof *M), *K = malloc(n * n * sizeof *K);
    double *scratch = malloc(n * n * sizeof *scratch);
    core_reduce *rd = NULL, *rb = NULL, *ra = NULL;
    double *r[12] = {0};
    int ok = 0;
    core_err e;
    core_err_clear(&e);
    T_CHECK(mask && M && K && scratch);
    if (!mask || !M || !K || !scratch)
        goto out;
    T_CHECK_EQ(core_reduce_masters_default(model, mask, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_create(n, mask, &rd, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_create(n, mask, &rb, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_create(n, mask, &ra, &e), CORE_OK);
    if (!rd || !rb || !ra)
        goto out;
    size_t nm = core_reduce_n_master(rd);
    T_CHECK_EQ(core_model_assemble(model, w, M, NULL, NULL, K, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_compute(rd, M, K, meth, it, &e), CORE_OK);
    core_code rc = core_reduce_compute_model(rb, model, w, meth, it, &e);
    T_CHECK_EQ(rc, CORE_OK);
    if (rc != CORE_OK) {
        fprintf(stderr, "banded reduction: %s: %s\n", e.where, e.detail);
        goto out;
    }
    T_CHECK(rb_rel_diff(core_reduce_transform(rb), core_reduce_transform(rd), n * nm) <= 1e-10);
    T_CHECK(rb_rel_diff(core_reduce_mass(rb), core_reduce_mass(rd), nm * nm) <= 1e-10);
    T_CHECK(rb_rel_diff(core_reduce_stiffness(rb), core_reduce_stiffness(rd), nm * nm) <= 1e-10);
    /* auto (and assemble with scratch NULL): dense up to CORE_REDUCE_DENSE_MAX_DOF DOFs, band
     * storage beyond, bit for bit */
    T_CHECK_EQ(core_reduce_compute_auto(ra, model, w, meth, it, &e), CORE_OK);
    const core_reduce *same = n > CORE_REDUCE_DENSE_MAX_DOF ? rb : rd;
    T_CHECK(memcmp(core_reduce_transform(ra), core_reduce_transform(same),
                   n * nm * sizeof(double)) == 0);
    T_CHECK(memcmp(core_reduce_stiffness(ra), core_reduce_stiffness(same),
                   nm * nm * sizeof(double)) == 0);
    for (int k = 0; k < 12; k++)
        r[k] = malloc(nm * nm * sizeof(double));
    for (int k = 0; k < 12; k++)
        if (!r[k])
            goto out;
    T_CHECK_EQ(core_reduce_assemble(rd, model, w, scratch, r[0], r[1], r[2], r[3], &e), CORE_OK);
    T_CHECK_EQ(core_reduce_assemble_band(rb, model, w, r[4], r[5], r[6], r[7], &e), CORE_OK);
    for (int k = 0; k < 4; k++)
        if (tb_max_abs(r[k], nm * nm) > 0)
            T_CHECK(rb_rel_diff(r[k + 4], r[k], nm * nm) <= 1e-10);
    T_CHECK_EQ(core_reduce_assemble(ra, model, w, NULL, r[8], r[9], r[10], r[11], &e), CORE_OK);
    for (int k = 0; k < 4; k++)
        T_CHECK(memcmp(r[k + 8], r[k + (n > CORE_REDUCE_DENSE_MAX_DOF ? 4 : 0)],
                       nm * nm * sizeof(double)) == 0);
    ok = 1;
out:
    for (int k = 0; k < 12; k++)
        free(r[k]);
    core_reduce_destroy(ra);
    core_reduce_destroy(rb);
    core_reduce_destroy(rd);
    free(scratch);
    free(K);
    free(M);
    free(mask);
    return ok;
}

T_TEST(reduce_banded_examples_match_dense)
{
    static const struct {
        const char *path;
        size_t refine;
    } ex[] = {
        {"../../examples/kaplan_45mw.json", 1},
        {"../../examples/kaplan_45mw.json", 16},
        {"../../examples/kaplan_45mw_brackets.json", 4},
        {"../../examples/generator_70mw.json", 16},
        {"../../examples/generator_74mva.json", 4},
        {"../../examples/kaplan_45mw.json", 32}, /* 1028 DOFs: beyond CORE_REDUCE_DENSE_MAX_DOF */
    };
    size_t beyond = 0;
    size_t compared = 0;
    for (size_t u = 0; u < sizeof ex / sizeof ex[0]; u++) {
        core_model *model = eb_model(ex[u].path, ex[u].refine, NULL);
        T_CHECK(model != NULL);
        if (!model)
            continue;
        beyond += core_model_n_dof(model) > CORE_REDUCE_DENSE_MAX_DOF;
        compared += (size_t)rb_compare(model, 125 * PI / 30, CORE_REDUCE_GUYAN, 0);
        compared += (size_t)rb_compare(model, 125 * PI / 30, CORE_REDUCE_IRS, 1);
        compared += (size_t)rb_compare(model, 0.0, CORE_REDUCE_IRS, 5);
        core_model_destroy(model);
    }
    T_CHECK_EQ(compared, 18);
    T_CHECK_EQ(beyond, 1); /* both paths of the automatic choice were taken */
}

T_TEST(reduce_banded_1500_elements_static_condensation)
{
    core_model *coarse = eb_model("../../examples/kaplan_45mw.json", 1, NULL);
    core_model *fine = eb_model("../../examples/kaplan_45mw.json", 300, NULL);
    T_CHECK(coarse && fine);
    core_reduce *rc = NULL, *rf = NULL;
    unsigned char *mc = NULL, *mf = NULL;
    if (!coarse || !fine)
        goto out;
    size_t nc = core_model_n_dof(coarse), nf = core_model_n_dof(fine);
    T_CHECK(core_model_n_nodes(fine) > 1500);
    mc = malloc(nc);
    mf = malloc(nf);
    core_err e;
    core_err_clear(&e);
    T_CHECK(mc && mf);
    if (!mc || !mf)
        goto out;
    T_CHECK_EQ(core_reduce_masters_default(coarse, mc, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_masters_default(fine, mf, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_create(nc, mc, &rc, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_create(nf, mf, &rf, &e), CORE_OK);
    if (!rc || !rf)
        goto out;
    T_CHECK_EQ(core_reduce_n_master(rf), core_reduce_n_master(rc));
    double w = 125 * PI / 30;
    T_CHECK_EQ(core_reduce_compute_model(rc, coarse, w, CORE_REDUCE_GUYAN, 0, &e), CORE_OK);
    T_CHECK_EQ(core_reduce_compute_model(rf, fine, w, CORE_REDUCE_GUYAN, 0, &e), CORE_OK);
    size_t nm = core_reduce_n_master(rc);
    const double *kc = core_reduce_stiffness(rc), *kf = core_reduce_stiffness(rf);
    T_CHECK(kc && kf);
    if (kc && kf) {
        double d = rb_rel_diff(kf, kc, nm * nm);
        T_CHECK(d <= 1e-8);
        if (getenv("RB_VERBOSE"))
            fprintf(stderr, "K_R 1500 elements vs 5: %.3g relative\n", d);
    }
out:
    core_reduce_destroy(rf);
    core_reduce_destroy(rc);
    free(mf);
    free(mc);
    core_model_destroy(fine);
    core_model_destroy(coarse);
}
