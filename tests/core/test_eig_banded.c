/* tests/core/test_eig_banded.c — the banded shift-invert eigen-solver (core/eig_banded.c)
 * against the dense state-space solve (core/eig.c) on every example unit and on refined
 * meshes (issue 12): frequencies and damping ratios within 1e-9, the same whirl labels, every
 * reported residual <= 1e-10; banded storage equal to the dense assembly entry for entry. */
#include <complex.h>
#include <lapacke.h>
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
#include "core/unbalance.h"
#include "tests/api/svg_check.h"
#include "tests/core/test_banded_model.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* tests/core/test_banded_model.h */
core_model *eb_model(const char *rel, size_t refine, int *geometry)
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

/* Every cut through the spectrum at rest, where each frequency is a degenerate x/y pair: the
 * mode just above the cut (the pair's partner, or the next pair) must be found by the banded
 * solver for the split into circular parts, and nothing above the cut may be reported. */
T_TEST(eig_banded_every_cut_at_rest)
{
    core_model *model = eb_model("../../examples/kaplan_45mw.json", 4, NULL);
    T_CHECK(model != NULL);
    if (!model)
        return;
    for (size_t k = 1; k <= 11; k++) {
        int refused = 0;
        T_CHECK_EQ(eb_compare(model, 0.0, k, &refused), k);
        T_CHECK_EQ(refused, 0);
    }
    core_model_destroy(model);
}

/* Campbell sweeps on both solvers: tracks, whirl labels and critical speeds agree (issue 12:
 * frequencies and damping 1e-9, critical speeds 1e-7); split into two ranges, the banded sweep
 * is bit-identical to the one-range sweep. */
T_TEST(eig_banded_campbell_matches_dense)
{
    static const char *const ex[] = {"../../examples/kaplan_45mw.json",
                                     "../../examples/kaplan_45mw_brackets.json",
                                     "../../examples/kaplan_45mw_c075.json"};
    static const double orders[] = {1.0, 2.0};
    enum { NS = 31 };
    double w[NS];
    for (size_t s = 0; s < NS; s++)
        w[s] = 2 * 125 * PI / 30 * (double)s / (NS - 1);
    for (size_t u = 0; u < sizeof ex / sizeof ex[0]; u++) {
        core_model *model = eb_model(ex[u], 4, NULL);
        T_CHECK(model != NULL);
        if (!model)
            continue;
        core_campbell_opts o = {6, 2, orders, 0, 0};
        core_campbell *cb[3] = {NULL, NULL, NULL};
        core_err e;
        core_err_clear(&e);
        for (int k = 0; k < 3; k++) {
            T_CHECK_EQ(core_campbell_create(model, w, NS, &o, &cb[k], &e), CORE_OK);
            if (!cb[k])
                continue;
            T_CHECK_EQ(core_campbell_set_solver(cb[k], k ? CORE_EIG_BANDED : CORE_EIG_DENSE, &e),
                       CORE_OK);
            /* k = 2: two ranges */
            if (k == 2) {
                T_CHECK_EQ(core_campbell_run_range(cb[k], 0, 13, NULL, NULL, &e), CORE_OK);
                T_CHECK_EQ(core_campbell_run_range(cb[k], 13, NS, NULL, NULL, &e), CORE_OK);
            } else {
                T_CHECK_EQ(core_campbell_run_range(cb[k], 0, NS, NULL, NULL, &e), CORE_OK);
            }
            T_CHECK_EQ(core_campbell_finish(cb[k], &e), CORE_OK);
        }
        if (cb[0] && cb[1] && cb[2]) {
            T_CHECK_EQ(core_campbell_solver(cb[0]), CORE_EIG_DENSE);
            T_CHECK_EQ(core_campbell_solver(cb[1]), CORE_EIG_BANDED);
            for (int k = 1; k < 3; k++) {
                T_CHECK_EQ(core_campbell_n_tracks(cb[k]), core_campbell_n_tracks(cb[0]));
                for (size_t t = 0; t < core_campbell_n_tracks(cb[0]); t++)
                    for (size_t s = 0; s < NS; s++) {
                        T_CHECK_REL(core_campbell_wd(cb[k], t, s), core_campbell_wd(cb[0], t, s),
                                    1e-9);
                        T_CHECK_ABS(core_campbell_zeta(cb[k], t, s),
                                    core_campbell_zeta(cb[0], t, s), 1e-9);
                        T_CHECK_EQ(core_campbell_whirl(cb[k], t, s),
                                   core_campbell_whirl(cb[0], t, s));
                    }
                if (k == 2)
                    for (size_t t = 0; t < core_campbell_n_tracks(cb[1]); t++)
                        for (size_t s = 0; s < NS; s++)
                            T_CHECK(core_campbell_wd(cb[2], t, s) ==
                                        core_campbell_wd(cb[1], t, s) ||
                                    (isnan(core_campbell_wd(cb[2], t, s)) &&
                                     isnan(core_campbell_wd(cb[1], t, s))));
                size_t nc = core_campbell_n_critical(cb[0]);
                T_CHECK(nc >= 4);
                T_CHECK_EQ(core_campbell_n_critical(cb[k]), nc);
                for (size_t i = 0; i < nc && i < core_campbell_n_critical(cb[k]); i++) {
                    const core_critical_speed *a = core_campbell_critical(cb[0], i);
                    const core_critical_speed *b = core_campbell_critical(cb[k], i);
                    T_CHECK_REL(b->omega, a->omega, 1e-7);
                    T_CHECK_EQ(b->track, a->track);
                    T_CHECK_EQ(b->whirl, a->whirl);
                    T_CHECK_ABS(b->zeta, a->zeta, 1e-7);
                }
            }
        }
        for (int k = 0; k < 3; k++)
            core_campbell_destroy(cb[k]);
        core_model_destroy(model);
    }
}

/* Mesh convergence of a uniform hinged-hinged Timoshenko shaft (rigid bearings at both ends,
 * k = 1e18 N/m: the end springs shift the frequencies by ~ 2 E I alpha^2 / (k L) < 1e-9):
 * the first four forward frequencies decrease monotonically on nested meshes (conforming
 * Rayleigh-Ritz bounds) towards the closed form (Timoshenko 1921; e.g. Han, Benaroya, Wei,
 * J. Sound Vib. 225 (1999) 935, hinged-hinged):
 *   E I a^4 - w^2 (rho A + rho I a^2 (1 + E / (kappa G))) + w^4 rho^2 I / (kappa G) = 0,
 * a = n pi / L, the lower root; within 1e-6 at 1000 elements. */
T_TEST(eig_banded_timoshenko_convergence)
{
    double L = 9.0, D = 0.6, E = 2.11e11, G = 8.12e10, rho = 7810.0;
    double nu = E / (2 * G) - 1, kappa = 6 * (1 + nu) / (7 + 6 * nu); /* solid circle, Cowper */
    double A = PI * D * D / 4, Iy = PI * D * D * D * D / 64;
    double exact[4];
    for (int k = 0; k < 4; k++) {
        double a = (k + 1) * PI / L;
        double qa = rho * rho * Iy / (kappa * G);
        double qb = rho * A + rho * Iy * a * a * (1 + E / (kappa * G));
        double qc = E * Iy * a * a * a * a;
        exact[k] = sqrt((qb - sqrt(qb * qb - 4 * qa * qc)) / (2 * qa));
    }
    static const size_t meshes[] = {10, 50, 250, 1000};
    double prev[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    for (size_t m = 0; m < 4; m++) {
        core_section s = {L, D, 0.0, E, G, rho, meshes[m]};
        core_bearing b[2];
        memset(b, 0, sizeof b);
        for (int i = 0; i < 2; i++) {
            b[i].z = i ? L : 0.0;
            b[i].coef.k[0][0] = b[i].coef.k[1][1] = 1e18;
        }
        core_unit u;
        memset(&u, 0, sizeof u);
        u.theory = CORE_THEORY_TIMOSHENKO;
        u.sections = &s;
        u.n_sections = 1;
        u.bearings = b;
        u.n_bearings = 2;
        core_model *model = NULL;
        core_err e;
        core_err_clear(&e);
        T_CHECK_EQ(core_model_create(&u, &model, &e), CORE_OK);
        if (!model)
            continue;
        core_eig_ws *ws = core_eig_ws_create_solver(model, CORE_EIG_BANDED, &e);
        core_modes *md =
            core_modes_create(core_model_n_dof(model), core_model_n_nodes(model), 8, &e);
        T_CHECK(ws && md);
        if (ws && md && core_eig_modes(model, 0.0, ws, md, &e) == CORE_OK) {
            double fw[4];
            size_t nf = 0;
            for (size_t i = 0; i < md->n_modes && nf < 4; i++)
                if (md->modes[i].whirl == CORE_WHIRL_FORWARD)
                    fw[nf++] = md->modes[i].wd;
            T_CHECK_EQ(nf, 4);
            for (size_t k = 0; k < nf; k++) {
                T_CHECK(fw[k] >= exact[k] * (1 - 1e-12)); /* an upper bound */
                T_CHECK(fw[k] < prev[k]);                 /* decreasing on nested meshes */
                prev[k] = fw[k];
                if (meshes[m] == 1000)
                    T_CHECK_REL(fw[k], exact[k], 1e-6);
            }
        } else {
            T_CHECK(0);
        }
        core_modes_destroy(md);
        core_eig_ws_destroy(ws);
        core_model_destroy(model);
    }
}

/* The unbalance response's band solve (core/unbalance.c) against a dense LAPACK solve of the
 * same dynamic stiffness, here in the test, on a unit with supports and speed tables. */
T_TEST(eig_banded_unbalance_matches_dense_solve)
{
    core_model *model = eb_model("../../examples/kaplan_45mw_brackets.json", 4, NULL);
    T_CHECK(model != NULL);
    if (!model)
        return;
    size_t n = core_model_n_dof(model), nn = n * n;
    static const double w[3] = {5.0, 13.09, 26.2};
    core_unbalance *ub = NULL;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_unbalance_create(model, w, 3, &ub, &e), CORE_OK);
    T_CHECK_EQ(core_unbalance_run_range(ub, 0, 3, NULL, NULL, &e), CORE_OK);
    double *M = malloc(4 * nn * sizeof *M);
    double complex *a = malloc(nn * sizeof *a), *q = malloc(n * sizeof *q);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    T_CHECK(M && a && q && ipiv);
    for (size_t s = 0; s < 3 && M && a && q && ipiv && ub; s++) {
        double *C = M + nn, *G = M + 2 * nn, *K = M + 3 * nn;
        T_CHECK_EQ(core_model_assemble(model, w[s], M, C, G, K, &e), CORE_OK);
        for (size_t k = 0; k < nn; k++)
            a[k] = (K[k] - w[s] * w[s] * M[k]) + I * (w[s] * (C[k] + w[s] * G[k]));
        core_model_unbalance_force(model, w[s], q);
        T_CHECK_EQ(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, a, (lapack_int)n, ipiv, q,
                                 (lapack_int)n),
                   0);
        double big = 0, diff = 0;
        for (size_t d = 0; d < n; d++) {
            if (cabs(q[d]) > big)
                big = cabs(q[d]);
            if (cabs(core_unbalance_q(ub, s, d) - q[d]) > diff)
                diff = cabs(core_unbalance_q(ub, s, d) - q[d]);
        }
        T_CHECK(big > 0);
        T_CHECK(diff <= 1e-10 * big);
    }
    free(ipiv);
    free(q);
    free(a);
    free(M);
    core_unbalance_destroy(ub);
    core_model_destroy(model);
}
