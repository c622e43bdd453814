/* tests/core/test_static_banded.c — stationary points through the band LU (core/static.c,
 * issue 12) against the dense path on the example units and refined meshes (state, tangent,
 * bearing loads within 1e-10; the linearization's modes within 1e-9), the automatic choice,
 * and a 1500-element static solve against the nodally exact coarse mesh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/report.h"
#include "api/unit.h"
#include "core/fe.h"
#include "core/static.h"
#include "tests/api/svg_check.h"
#include "tests/core/test_banded_model.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* The model of an example unit refined (NULL with geometry bearings: api evaluates them). */
static core_model *sb_model(const char *rel, size_t refine)
{
    int geometry = 0;
    core_model *m = eb_model(rel, refine, &geometry);
    if (m && geometry) {
        core_model_destroy(m);
        return NULL;
    }
    return m;
}

/* Dense against banded stationary point of model at spin w; with_modes also the
 * linearization's modes. Returns 1 when compared. */
static int sb_compare(const core_model *model, double w, int with_modes)
{
    core_err e;
    core_err_clear(&e);
    size_t n = core_model_n_dof(model), nb = core_model_unit(model)->n_bearings;
    core_static_ws *wd = core_static_ws_create_solver(model, CORE_EIG_DENSE, &e);
    core_static_ws *wb = core_static_ws_create_solver(model, CORE_EIG_BANDED, &e);
    core_static_result *rd = core_static_result_create(model, 6, &e);
    core_static_result *rb = core_static_result_create(model, 6, &e);
    /* on top of the unit's own loads, 1 kN x and -0.5 kN y on every shaft node, so that units
     * without constant loads have a state to compare too */
    double *f = calloc(n, sizeof *f);
    int ok = 0;
    T_CHECK(wd && wb && rd && rb && f);
    if (!wd || !wb || !rd || !rb || !f)
        goto out;
    for (size_t i = 0; i < core_model_n_shaft_dof(model); i += 4) {
        f[i] = 1e3;
        f[i + 1] = -5e2;
    }
    core_code (*fn)(const core_model *, double, const double *, const core_static_params *,
                    core_static_ws *, core_progress_fn, void *, core_static_result *, core_err *) =
        with_modes ? core_static_solve : core_static_solve_point;
    T_CHECK_EQ(fn(model, w, f, NULL, wd, NULL, NULL, rd, &e), CORE_OK);
    core_code rc = fn(model, w, f, NULL, wb, NULL, NULL, rb, &e);
    T_CHECK_EQ(rc, CORE_OK);
    if (rc != CORE_OK) {
        fprintf(stderr, "banded static: %s: %s\n", e.where, e.detail);
        goto out;
    }
    T_CHECK_EQ(rb->found, rd->found);
    T_CHECK_EQ(rb->load_factor, rd->load_factor);
    T_CHECK_EQ(rb->steps, rd->steps);
    double qm = tb_max_abs(rd->q, n);
    T_CHECK(qm > 0);
    T_CHECK(tb_max_diff(rb->q, rd->q, n) <= 1e-10 * qm);
    double lm = tb_max_abs(rd->bearing_load, 2 * nb);
    T_CHECK(tb_max_diff(rb->bearing_load, rd->bearing_load, 2 * nb) <= 1e-10 * fmax(lm, 1));
    T_CHECK_ABS(rb->ecc_hub, rd->ecc_hub, 1e-10);
    T_CHECK_ABS(rb->ecc_rim_top, rd->ecc_rim_top, 1e-10);
    if (rd->k_tangent && rb->k_tangent) {
        double km = tb_max_abs(rd->k_tangent, n * n);
        /* the same tangent: the band holds every entry of the dense one */
        T_CHECK(tb_max_diff(rb->k_tangent, rd->k_tangent, n * n) <= 1e-12 * km);
    }
    if (with_modes) {
        /* banded from CORE_EIG_AUTO_MIN_DOF DOFs on unless it falls back (massless shafts) */
        unsigned char *mask = malloc(n);
        size_t massless = mask ? core_model_massless_dofs(model, mask) : 0;
        free(mask);
        T_CHECK(rb->modes->solver == CORE_EIG_BANDED || n < CORE_EIG_AUTO_MIN_DOF || massless);
        T_CHECK_EQ(rd->modes->solver, CORE_EIG_DENSE);
        T_CHECK_EQ(rb->modes->n_modes, rd->modes->n_modes);
        for (size_t i = 0; i < rd->modes->n_modes && i < rb->modes->n_modes; i++) {
            T_CHECK_REL(rb->modes->modes[i].wd, rd->modes->modes[i].wd, 1e-9);
            T_CHECK_ABS(rb->modes->modes[i].zeta, rd->modes->modes[i].zeta, 1e-9);
            T_CHECK_EQ(rb->modes->modes[i].whirl, rd->modes->modes[i].whirl);
        }
    }
    ok = 1;
out:
    free(f);
    core_static_result_destroy(rb);
    core_static_result_destroy(rd);
    core_static_ws_destroy(wb);
    core_static_ws_destroy(wd);
    return ok;
}

T_TEST(static_banded_examples_match_dense)
{
    static const struct {
        const char *path;
        size_t max_refine;
        int modes; /* the banded eigen-solve completes (no massless stiffness-damped shaft) */
    } ex[] = {
        {"../../examples/kaplan_45mw.json", 16, 1},
        {"../../examples/kaplan_45mw_brackets.json", 16, 1},
        {"../../examples/kaplan_45mw_c075.json", 4, 1},
        {"../../examples/generator_70mw.json", 16, 1},
        {"../../examples/generator_70mw_d_5pct.json", 4, 1}, /* nonlinear pull */
        {"../../examples/generator_74mva.json", 4, 1},
    };
    size_t compared = 0;
    for (size_t u = 0; u < sizeof ex / sizeof ex[0]; u++)
        for (size_t r = 1; r <= ex[u].max_refine; r *= 4) {
            core_model *model = sb_model(ex[u].path, r);
            T_CHECK(model != NULL);
            if (getenv("SB_VERBOSE") && model)
                fprintf(stderr, "%s x%zu: %zu DOFs\n", ex[u].path, r, core_model_n_dof(model));
            if (!model)
                continue;
            compared += (size_t)sb_compare(model, 125 * PI / 30, 0);
            if (ex[u].modes)
                compared += (size_t)sb_compare(model, 125 * PI / 30, 1);
            core_model_destroy(model);
        }
    T_CHECK_EQ(compared, 30);
}

/* The automatic choice: dense up to CORE_STATIC_DENSE_MAX_DOF (k_tangent kept), banded
 * beyond (no n x n tangent). */
T_TEST(static_banded_auto_choice)
{
    core_model *small = sb_model("../../examples/kaplan_45mw.json", 1);
    core_model *big = sb_model("../../examples/kaplan_45mw.json", 64);
    T_CHECK(small && big);
    if (small && big) {
        T_CHECK(core_model_n_dof(small) <= CORE_STATIC_DENSE_MAX_DOF);
        T_CHECK(core_model_n_dof(big) > CORE_STATIC_DENSE_MAX_DOF);
        T_CHECK_EQ(core_static_solver_auto(small, CORE_EIG_AUTO), CORE_EIG_DENSE);
        T_CHECK_EQ(core_static_solver_auto(big, CORE_EIG_AUTO), CORE_EIG_BANDED);
        T_CHECK_EQ(core_static_solver_auto(big, CORE_EIG_DENSE), CORE_EIG_DENSE);
        core_err e;
        core_err_clear(&e);
        core_static_result *r = core_static_result_create(big, 1, &e);
        T_CHECK(r != NULL && r->k_tangent == NULL);
        core_static_result_destroy(r);
    }
    core_model_destroy(big);
    core_model_destroy(small);
}

/* Shaft elements with the exact static shape functions give the exact nodal displacements
 * under nodal loads and springs, so a 1500-element mesh (300 x the 45 MW example's 5, banded)
 * must reproduce the coarse mesh's (dense) displacements at the coarse nodes. */
T_TEST(static_banded_1500_elements_nodally_exact)
{
    core_model *coarse = sb_model("../../examples/kaplan_45mw.json", 1);
    core_model *fine = sb_model("../../examples/kaplan_45mw.json", 300);
    T_CHECK(coarse && fine);
    if (!coarse || !fine)
        goto out;
    size_t nc = core_model_n_nodes(coarse), nf = core_model_n_nodes(fine);
    T_CHECK(nf > 1500);
    core_err e;
    core_err_clear(&e);
    core_static_ws *wc = core_static_ws_create(coarse, &e);
    core_static_ws *wf = core_static_ws_create(fine, &e);
    core_static_result *rc = core_static_result_create(coarse, 1, &e);
    core_static_result *rf = core_static_result_create(fine, 1, &e);
    T_CHECK(wc && wf && rc && rf);
    if (wc && wf && rc && rf) {
        double w = 125 * PI / 30;
        T_CHECK_EQ(core_static_solve_point(coarse, w, NULL, NULL, wc, NULL, NULL, rc, &e), CORE_OK);
        T_CHECK_EQ(core_static_solve(fine, w, NULL, NULL, wf, NULL, NULL, rf, &e), CORE_OK);
        T_CHECK(rf->found && rc->found);
        T_CHECK_EQ(rf->modes->solver, CORE_EIG_BANDED);
        /* bearing loads and the turbine's displacement (nodes of both meshes) */
        size_t nb = core_model_unit(coarse)->n_bearings;
        double lm = tb_max_abs(rc->bearing_load, 2 * nb);
        T_CHECK(lm > 0);
        T_CHECK(tb_max_diff(rf->bearing_load, rc->bearing_load, 2 * nb) <= 1e-8 * lm);
        T_CHECK_REL(rf->turbine_radius, rc->turbine_radius, 1e-8);
        if (getenv("SB_VERBOSE"))
            fprintf(stderr, "%zu / %zu nodes: turbine radius %.12g / %.12g m\n", nc, nf,
                    rc->turbine_radius, rf->turbine_radius);
    }
    core_static_result_destroy(rf);
    core_static_result_destroy(rc);
    core_static_ws_destroy(wf);
    core_static_ws_destroy(wc);
out:
    core_model_destroy(fine);
    core_model_destroy(coarse);
}

/* The nonlinear pull on a fine massless shaft (generator_70mw_d_5pct: two Euler–Bernoulli
 * elements, nodally exact) refined x80 (dense path) and x300 (band storage): K q cancels terms
 * of EI / l_e^3, so Newton's residual test tol ||K q|| falls below the rounding of K q and
 * the continuation used to give up at load factor 0 ("stator contact"); it stops at the
 * rounding floor now (core/static.c STATIC_FLOOR_ULPS) and finds the coarse mesh's state, up
 * to what the fine K's conditioning resolves. */
T_TEST(static_fine_mesh_nonlinear_pull_rounding_floor)
{
    core_model *coarse = sb_model("../../examples/generator_70mw_d_5pct.json", 1);
    T_CHECK(coarse != NULL);
    if (!coarse)
        return;
    double w = 125 * PI / 30;
    core_err e;
    core_err_clear(&e);
    core_static_ws *wc = core_static_ws_create(coarse, &e);
    core_static_result *rc = core_static_result_create(coarse, 1, &e);
    T_CHECK(wc && rc);
    if (wc && rc) {
        T_CHECK_EQ(core_static_solve_point(coarse, w, NULL, NULL, wc, NULL, NULL, rc, &e), CORE_OK);
        T_CHECK(rc->found && rc->ecc_hub > 0.1);
        static const size_t refine[] = {80, 300};
        for (size_t i = 0; i < 2 && rc->found; i++) {
            core_model *fine = sb_model("../../examples/generator_70mw_d_5pct.json", refine[i]);
            core_static_ws *wf = fine ? core_static_ws_create(fine, &e) : NULL;
            core_static_result *rf = fine ? core_static_result_create(fine, 1, &e) : NULL;
            T_CHECK(wf && rf);
            if (wf && rf) {
                T_CHECK_EQ(core_static_solve_point(fine, w, NULL, NULL, wf, NULL, NULL, rf, &e),
                           CORE_OK);
                T_CHECK(rf->found);
                T_CHECK_EQ(rf->load_factor, 1.0);
                T_CHECK_REL(rf->ecc_hub, rc->ecc_hub, 1e-6);
                if (getenv("SB_VERBOSE"))
                    fprintf(stderr, "x%zu (%zu DOFs): ecc %.12g / %.12g\n", refine[i],
                            core_model_n_dof(fine), rf->ecc_hub, rc->ecc_hub);
            }
            core_static_result_destroy(rf);
            core_static_ws_destroy(wf);
            core_model_destroy(fine);
        }
    }
    core_static_result_destroy(rc);
    core_static_ws_destroy(wc);
    core_model_destroy(coarse);
}
