/* tests/core/test_eig_banded.c — the banded shift-invert eigen-solver (core/eig_banded.c)
 * against the dense state-space solve (core/eig.c) on every example unit and on refined
 * meshes (issue 12): frequencies and damping ratios within 1e-9, the same whirl labels, every
 * reported residual <= 1e-10; banded storage equal to the dense assembly entry for entry. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/report.h"
#include "api/unit.h"
#include "core/campbell.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/mem.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* The model of an example unit with every section's element count times refine; *geometry
 * (may be NULL) tells whether a bearing is a geometry bearing, whose coefficients api
 * evaluates per job (api/job_bearing.c): its core model alone has no bearing stiffness. */
static core_model *eb_model(const char *rel, size_t refine, int *geometry)
{
    size_t len = 0;
    char *json = t_read_data(rel, &len); /* rel is relative to tests/data */
    if (!json)
        return NULL;
    api_unit *unit = NULL;
    api_report rep;
    api_report_init(&rep);
    core_model *model = NULL;
    if (api_unit_parse(json, len, &unit, &rep) == CORE_OK) {
        core_unit u = *api_unit_core(unit);
        if (geometry) {
            *geometry = 0;
            for (size_t i = 0; i < u.n_bearings; i++)
                *geometry |= u.bearings[i].geometry != NULL;
        }
        core_section *sec = malloc(u.n_sections * sizeof *sec);
        if (sec) {
            for (size_t i = 0; i < u.n_sections; i++) {
                sec[i] = u.sections[i];
                sec[i].elements *= refine;
            }
            u.sections = sec;
            core_err e;
            core_err_clear(&e);
            if (core_model_create(&u, &model, &e) != CORE_OK)
                model = NULL;
            free(sec);
        }
    }
    api_unit_destroy(unit);
    free(json);
    return model;
}

/* Banded against dense at spin w: n_modes modes. Returns the number of modes compared; 0 and
 * *refused = 1 when the banded solver refused (CORE_E_NOCONV), after checking that AUTO then
 * gives the dense result. */
static size_t eb_compare(const core_model *model, double w, size_t n_modes, int *refused)
{
    core_err e;
    core_err_clear(&e);
    size_t n = core_model_n_dof(model), nn = core_model_n_nodes(model);
    core_eig_ws *wd = core_eig_ws_create_solver(model, CORE_EIG_DENSE, &e);
    core_eig_ws *wb = core_eig_ws_create_solver(model, CORE_EIG_BANDED, &e);
    core_modes *md = core_modes_create(n, nn, n_modes, &e);
    core_modes *mb = core_modes_create(n, nn, n_modes, &e);
    size_t cmp = 0;
    *refused = 0;
    T_CHECK(wd && wb && md && mb);
    if (!wd || !wb || !md || !mb)
        goto out;
    T_CHECK_EQ(core_eig_ws_solver(wd), CORE_EIG_DENSE);
    T_CHECK_EQ(core_eig_ws_solver(wb), CORE_EIG_BANDED);
    T_CHECK_EQ(core_eig_modes(model, w, wd, md, &e), CORE_OK);
    core_code rc = core_eig_modes(model, w, wb, mb, &e);
    if (rc == CORE_E_NOCONV) {
        /* a clear refusal, and AUTO (when it picks banded) falls back to the dense answer */
        *refused = 1;
        T_CHECK(strstr(e.detail, "complete set") != NULL);
        core_eig_ws *wa = core_eig_ws_create_solver(model, CORE_EIG_AUTO, &e);
        T_CHECK(wa != NULL);
        if (wa) {
            T_CHECK_EQ(core_eig_modes(model, w, wa, mb, &e), CORE_OK);
            T_CHECK_EQ(mb->solver, CORE_EIG_DENSE);
            T_CHECK_EQ(mb->n_modes, md->n_modes);
            if (mb->n_modes)
                T_CHECK_REL(mb->modes[0].wd, md->modes[0].wd, 1e-12);
        }
        core_eig_ws_destroy(wa);
        goto out;
    }
    T_CHECK_EQ(rc, CORE_OK);
    if (rc != CORE_OK) {
        fprintf(stderr, "banded: %s: %s\n", e.where, e.detail);
        goto out;
    }
    T_CHECK_EQ(mb->solver, CORE_EIG_BANDED);
    T_CHECK_EQ(md->solver, CORE_EIG_DENSE);
    T_CHECK_EQ(mb->n_modes, md->n_modes);
    for (size_t i = 0; i < md->n_modes && i < mb->n_modes; i++) {
        const core_mode *a = &md->modes[i], *b = &mb->modes[i];
        T_CHECK_REL(b->wd, a->wd, 1e-9);
        T_CHECK_ABS(b->zeta, a->zeta, 1e-9);
        T_CHECK_EQ(b->whirl, a->whirl);
        T_CHECK_ABS(b->whirl_ratio, a->whirl_ratio, 1e-6);
        T_CHECK(b->residual <= 1e-10);
        T_CHECK(a->residual <= 1e-10);
        /* the same shape (both scaled to a unit largest translation, phase 0) */
        T_CHECK(core_mac(n, a->shape, b->shape) > 1 - 1e-8);
        cmp++;
    }
out:
    core_modes_destroy(mb);
    core_modes_destroy(md);
    core_eig_ws_destroy(wb);
    core_eig_ws_destroy(wd);
    return cmp;
}

T_TEST(eig_banded_assembly_matches_dense)
{
    core_model *model = eb_model("../../examples/kaplan_45mw_brackets.json", 2, NULL);
    T_CHECK(model != NULL);
    if (!model)
        return;
    size_t n = core_model_n_dof(model), kd = core_model_band_kd(model), ld = 2 * kd + 1;
    double *d[4], *b[4];
    size_t *pos = malloc(n * sizeof *pos);
    for (int k = 0; k < 4; k++) {
        d[k] = malloc(n * n * sizeof(double));
        b[k] = malloc(ld * n * sizeof(double));
    }
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_model_assemble(model, 40.0, d[0], d[1], d[2], d[3], &e), CORE_OK);
    T_CHECK_EQ(core_model_assemble_band(model, 40.0, b[0], b[1], b[2], b[3], &e), CORE_OK);
    core_model_band_order(model, pos);
    /* three supports, each right after its journal's node: kd = 4 + 2 + 3 */
    T_CHECK_EQ(kd, 9);
    size_t bad = 0, outside = 0;
    for (int k = 0; k < 4; k++)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                double v = d[k][i + j * n];
                size_t pi = pos[i], pj = pos[j];
                size_t dist = pi > pj ? pi - pj : pj - pi;
                if (dist > kd) {
                    outside += v != 0;
                    continue;
                }
                if (b[k][kd + pi - pj + pj * ld] != v)
                    bad++;
            }
    T_CHECK_EQ(bad, 0);
    T_CHECK_EQ(outside, 0);
    for (int k = 0; k < 4; k++) {
        free(d[k]);
        free(b[k]);
    }
    free(pos);
    core_model_destroy(model);
}

T_TEST(eig_banded_examples_match_dense)
{
    /* every example unit; x16 only where it is cheap for the dense reference */
    static const struct {
        const char *path;
        size_t max_refine;
    } ex[] = {
        {"../../examples/kaplan_45mw.json", 16},
        {"../../examples/kaplan_45mw_brackets.json", 16},
        {"../../examples/kaplan_45mw_c075.json", 4},
        {"../../examples/kaplan_45mw_c125.json", 4},
        {"../../examples/kaplan_45mw_ft41.json", 4},
        {"../../examples/kaplan_45mw_ft69.json", 4},
        {"../../examples/generator_70mw.json", 16},
        {"../../examples/generator_70mw_d_5pct.json", 4},
        {"../../examples/generator_74mva.json", 4},
        {"../../examples/kaplan_45mw_static_loads.json", 4},
        {"../../examples/generator_tilting_pad.json", 4},
        {"../../examples/kaplan_45mw_computed_bearings.json", 1},
    };
    const char *only = getenv("EB_ONLY");
    for (size_t u = 0; u < sizeof ex / sizeof ex[0]; u++)
        for (size_t r = 1; r <= ex[u].max_refine; r *= 4) {
            if (only && !strstr(ex[u].path, only))
                continue;
            int geometry = 0;
            core_model *model = eb_model(ex[u].path, r, &geometry);
            T_CHECK(model != NULL);
            if (!model)
                continue;
            if (geometry) { /* computed bearings: through api jobs (test_eig_banded_job.c) */
                core_model_destroy(model);
                continue;
            }
            unsigned char *mask = malloc(core_model_n_dof(model));
            size_t massless = mask ? core_model_massless_dofs(model, mask) : 0;
            free(mask);
            /* at rest (degenerate pairs) and at the rated speed */
            int ref0 = 0, ref1 = 0;
            size_t c0 = eb_compare(model, 0.0, 8, &ref0);
            size_t c1 = eb_compare(model, 125 * PI / 30, 8, &ref1);
            /* the banded solver may refuse only behind the -1/b cluster of a massless,
             * stiffness-damped shaft (papers B/D/E); otherwise it delivers all modes */
            T_CHECK(ref0 ? massless > 0 : c0 >= 4);
            T_CHECK(ref1 ? massless > 0 : c1 >= 4);
            if (getenv("EB_VERBOSE"))
                fprintf(stderr, "%s x%zu: %zu DOFs, %zu massless: %zu%s / %zu%s modes\n",
                        ex[u].path, r, core_model_n_dof(model), massless, c0,
                        ref0 ? " (refused)" : "", c1, ref1 ? " (refused)" : "");
            core_model_destroy(model);
        }
}
