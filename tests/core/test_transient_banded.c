/* tests/core/test_transient_banded.c — the transient on a reduced model with M, C, G, K in band
 * storage (core_transient_params.storage, issue 12) against the same simulation with dense
 * n x n matrices, on the 45 MW example refined past CORE_REDUCE_DENSE_MAX_DOF (both paths can
 * run there): the turbine's orbit and the final state agree to 1e-7 relative, at the start
 * speed and after core_transient_set_speed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fe.h"
#include "core/reduce.h"
#include "core/transient.h"
#include "tests/core/test_banded_model.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* One reduced simulation of model with rd on storage s: 30 revolutions from rest at w, then
 * (when w2 > 0) 30 more after set_speed(w2), starting from the first run's final state.
 * out: the final reduced state (2 nr), the turbine's largest radius and the last turbine x. */
static int tb_run(const core_model *model,
                  core_reduce *rd,
                  core_eig_solver s,
                  double w,
                  double w2,
                  double *state,
                  double *radius,
                  double *x_last)
{
    size_t n = core_model_n_dof(model), nr = core_reduce_n_master(rd);
    size_t tn = core_model_turbine_node(model);
    size_t out_dofs[2] = {core_dof(tn, CORE_DOF_X), core_dof(tn, CORE_DOF_Y)};
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = w;
    p.revolutions = 30;
    p.n_out = 2;
    p.out_dofs = out_dofs;
    p.n_samples = 50;
    p.storage = s;
    core_transient *tr = NULL;
    core_err e;
    core_err_clear(&e);
    /* GIVEN reads q0, v0 at every start: rest first, then the previous speed's final state
     * (continuation, as api/job_rub.c's bifurcation) */
    double *q = calloc(n, sizeof *q), *v = calloc(n, sizeof *v);
    int ok = 0;
    T_CHECK(q && v);
    p.initial = CORE_TRANSIENT_GIVEN;
    p.q0 = q;
    p.v0 = v;
    core_code rc = q && v ? core_transient_create(model, rd, &p, &tr, &e) : CORE_E_NOMEM;
    T_CHECK_EQ(rc, CORE_OK);
    if (rc == CORE_OK)
        rc = core_transient_run(tr, NULL, NULL, &e);
    T_CHECK_EQ(rc, CORE_OK);
    if (rc == CORE_OK && w2 > 0) {
        core_transient_state(tr, q, v);
        rc = core_transient_set_speed(tr, w2, &e);
        if (rc == CORE_OK)
            rc = core_transient_run(tr, NULL, NULL, &e);
        T_CHECK_EQ(rc, CORE_OK);
    }
    if (rc == CORE_OK) {
        const core_transient_result *r = core_transient_result_get(tr);
        memcpy(state, core_transient_state(tr, NULL, NULL), 2 * nr * sizeof *state);
        *radius = r->radius_max;
        *x_last = r->n_samples ? r->sample_q[(r->n_samples - 1) * 2] : 0;
        ok = r->n_samples == 50;
    } else {
        fprintf(stderr, "transient (%s): %s: %s\n", core_eig_solver_name(s), e.where, e.detail);
    }
    core_transient_destroy(tr);
    free(v);
    free(q);
    return ok;
}

T_TEST(transient_banded_reduced_matches_dense)
{
    core_model *model = eb_model("../../examples/kaplan_45mw.json", 32, NULL);
    T_CHECK(model != NULL);
    if (!model)
        return;
    size_t n = core_model_n_dof(model);
    T_CHECK(n > CORE_REDUCE_DENSE_MAX_DOF); /* AUTO takes the band path here */
    unsigned char *mask = malloc(n);
    core_reduce *rd = NULL;
    core_err e;
    core_err_clear(&e);
    T_CHECK(mask != NULL);
    if (mask && core_reduce_masters_default(model, mask, &e) == CORE_OK &&
        core_reduce_create(n, mask, &rd, &e) == CORE_OK &&
        core_reduce_compute_auto(rd, model, 125 * PI / 30, CORE_REDUCE_IRS, 1, &e) == CORE_OK) {
        size_t nr = core_reduce_n_master(rd);
        double *sd = malloc(2 * nr * sizeof *sd), *sb = malloc(2 * nr * sizeof *sb);
        double rdn = 0, rbn = 0, xd = 0, xb = 0;
        T_CHECK(sd && sb);
        for (int pass = 0; pass < 2 && sd && sb; pass++) {
            double w2 = pass ? 150 * PI / 30 : 0;
            int okd = tb_run(model, rd, CORE_EIG_DENSE, 125 * PI / 30, w2, sd, &rdn, &xd);
            int okb = tb_run(model, rd, CORE_EIG_AUTO, 125 * PI / 30, w2, sb, &rbn, &xb);
            T_CHECK(okd && okb);
            if (!okd || !okb)
                break;
            T_CHECK(rdn > 1e-7); /* the unbalance makes a real orbit */
            T_CHECK_REL(rbn, rdn, 1e-7);
            T_CHECK_REL(xb, xd, 1e-6);
            double sq = tb_max_abs(sd, nr), sv = tb_max_abs(sd + nr, nr);
            T_CHECK(tb_max_diff(sb, sd, nr) <= 1e-7 * sq);
            T_CHECK(tb_max_diff(sb + nr, sd + nr, nr) <= 1e-7 * sv);
            if (getenv("TB_VERBOSE"))
                fprintf(stderr, "pass %d: radius %.9g / %.9g, q %.2e of %.2e\n", pass, rbn, rdn,
                        tb_max_diff(sb, sd, nr), sq);
        }
        free(sb);
        free(sd);
    } else {
        T_CHECK(0);
        fprintf(stderr, "reduction: %s: %s\n", e.where, e.detail);
    }
    /* an unknown storage is refused, naming it */
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = 10;
    p.storage = (core_eig_solver)7;
    core_transient *tr = NULL;
    core_err_clear(&e);
    if (rd) {
        T_CHECK_EQ(core_transient_create(model, rd, &p, &tr, &e), CORE_E_INVALID);
        T_CHECK_STR(e.where, "storage");
    }
    core_reduce_destroy(rd);
    free(mask);
    core_model_destroy(model);
}
