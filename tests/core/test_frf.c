/* tests/core/test_frf.c — frequency response functions (core/frf.c), issue 17: a rigid disk
 * midway between two equal isotropic bearings has the translational receptance
 * H(w) = 1/(k - m w^2 + i c w) (k, c the bearings' sums; the tilt is decoupled by symmetry);
 * with a massless Euler-Bernoulli shaft each bearing acts in series with a cantilever of
 * length a clamped at the disk, k + i w c -> (1/(k + i w c) + a^3/(3 EI))^-1 (exact for cubic
 * elements; the rigid form is its EI -> infinity limit, not computed directly because a
 * near-rigid shaft leaves the solve ill-conditioned);
 * at zero spin with symmetric K and C the receptances are reciprocal, H_ij = H_ji, and
 * gyroscopics at a nonzero spin break that. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/report.h"
#include "api/unit.h"
#include "core/fe.h"
#include "core/frf.h"
#include "core/mem.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* The model of an example unit with every section's element count times refine (relative to
 * tests/data, tests/api/svg_check.h), as tests/core/test_eig_banded.c. */
static core_model *eb_model(const char *rel, size_t refine)
{
    size_t len = 0;
    char *json = t_read_data(rel, &len);
    if (!json)
        return NULL;
    api_unit *unit = NULL;
    api_report rep;
    api_report_init(&rep);
    core_model *model = NULL;
    if (api_unit_parse(json, len, &unit, &rep) == CORE_OK) {
        core_unit u = *api_unit_core(unit);
        core_section *sec = malloc(u.n_sections * sizeof *sec);
        if (sec) {
            for (size_t i = 0; i < u.n_sections; i++) {
                sec[i] = u.sections[i];
                sec[i].elements *= refine;
            }
            u.sections = sec;
            if (core_model_create(&u, &model, NULL) != CORE_OK)
                model = NULL;
            free(sec);
        }
    }
    api_unit_destroy(unit);
    free(json);
    return model;
}

typedef struct disk_rotor {
    core_section s;
    core_rigid_body disk;
    core_bearing br[2];
    core_unit u;
} disk_rotor;

/* Massless steel shaft of 1 m, d = 0.3 m. */
static void disk_init(disk_rotor *r, double disk_z, double kb, double cb)
{
    memset(r, 0, sizeof *r);
    core_section s = {1.0, 0.3, 0.0, 2e11, 8e10, 0.0, 4};
    r->s = s;
    strcpy(r->disk.name, "disk");
    r->disk.z = disk_z;
    r->disk.mass = 800;
    r->disk.jp = 120;
    r->disk.jt = 70;
    for (int b = 0; b < 2; b++) {
        snprintf(r->br[b].name, sizeof r->br[b].name, "bearing %d", b);
        r->br[b].z = b;
        r->br[b].coef.k[0][0] = r->br[b].coef.k[1][1] = kb;
        r->br[b].coef.c[0][0] = r->br[b].coef.c[1][1] = cb;
    }
    r->u.theory = CORE_THEORY_EULER_BERNOULLI;
    r->u.sections = &r->s;
    r->u.n_sections = 1;
    r->u.bodies = &r->disk;
    r->u.n_bodies = 1;
    r->u.bearings = r->br;
    r->u.n_bearings = 2;
}

/* 4 elements: 20 DOFs (a band wider than the matrix: LAPACK takes it); 16 elements: 68 DOFs. */
T_TEST(frf_rigid_disk_closed_form)
{
    for (size_t n_el = 4; n_el <= 16; n_el += 12) {
        disk_rotor r;
        const double kb = 4e7, cb = 2e4, m = 800;
        disk_init(&r, 0.5, kb, cb);
        r.s.elements = n_el;
        core_model *model = NULL;
        core_err err;
        core_err_clear(&err);
        T_CHECK_EQ(core_model_create(&r.u, &model, &err), CORE_OK);
        if (!model)
            return;
        size_t dn = core_model_body_node(model, 0);
        double w[5] = {0, 50, 300, 400, 2000}; /* through the resonance (~310 rad/s) */
        size_t outs[2] = {core_dof(dn, CORE_DOF_X), core_dof(dn, CORE_DOF_Y)};
        core_frf *f = NULL;
        /* spin 30 rad/s: gyroscopics act on the tilt only, which the centred force leaves alone */
        T_CHECK_EQ(core_frf_create(model, 30.0, w, 5, outs[0], outs, 2, &f, &err), CORE_OK);
        if (f) {
            T_CHECK_EQ(core_frf_run_range(f, 0, 2, NULL, NULL, &err), CORE_OK);
            T_CHECK_EQ(core_frf_run_range(f, 2, 5, NULL, NULL, &err), CORE_OK);
            for (size_t i = 0; i < 5; i++) {
                double EI = 2e11 * 3.14159265358979323846 * pow(0.3, 4) / 64.0, a = 0.5;
                double complex z = 1.0 / (1.0 / (kb + I * cb * w[i]) + a * a * a / (3.0 * EI));
                double complex want = 1.0 / (2.0 * z - m * w[i] * w[i]);
                double complex got = core_frf_h(f, i, 0);
                T_CHECK_REL(cabs(got - want) / cabs(want), 0, 1e-10);
                T_CHECK(cabs(core_frf_h(f, i, 1)) <= 1e-8 * cabs(want)); /* no cross response */
            }
            core_frf_destroy(f);
        }
        core_model_destroy(model);
    }
}

/* H_ij = H_ji at zero spin for an off-centre disk and anisotropic, symmetric bearings, between
 * a translation at the disk and a rotation at a bearing; not so at 40 rad/s (G is skew). */
T_TEST(frf_reciprocity_at_zero_spin)
{
    disk_rotor r;
    disk_init(&r, 0.3, 3e7, 1.5e4);
    r.br[1].coef.k[1][1] = 5e7;
    r.br[1].coef.k[0][1] = r.br[1].coef.k[1][0] = 8e6;
    r.br[0].coef.c[0][1] = r.br[0].coef.c[1][0] = 3e3;
    core_model *model = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&r.u, &model, &err), CORE_OK);
    if (!model)
        return;
    size_t i_dof = core_dof(core_model_body_node(model, 0), CORE_DOF_X);
    size_t j_dof = core_dof(core_model_bearing_node(model, 1), CORE_DOF_RY);
    double w[3] = {20, 150, 600};
    for (int spin = 0; spin < 2; spin++) {
        core_frf *fi = NULL, *fj = NULL;
        double om = spin ? 40.0 : 0.0;
        T_CHECK_EQ(core_frf_create(model, om, w, 3, i_dof, &j_dof, 1, &fi, &err), CORE_OK);
        T_CHECK_EQ(core_frf_create(model, om, w, 3, j_dof, &i_dof, 1, &fj, &err), CORE_OK);
        if (fi && fj) {
            T_CHECK_EQ(core_frf_run_range(fi, 0, 3, NULL, NULL, &err), CORE_OK);
            T_CHECK_EQ(core_frf_run_range(fj, 0, 3, NULL, NULL, &err), CORE_OK);
            for (size_t k = 0; k < 3; k++) {
                double complex a = core_frf_h(fi, k, 0), b = core_frf_h(fj, k, 0);
                T_CHECK(cabs(a) > 0);
                if (spin == 0)
                    T_CHECK_REL(cabs(a - b) / cabs(a), 0, 1e-10);
                else
                    T_CHECK(cabs(a - b) > 1e-3 * cabs(a));
            }
        }
        core_frf_destroy(fi);
        core_frf_destroy(fj);
    }
    core_model_destroy(model);
}

T_TEST(frf_rejects_bad_dof)
{
    disk_rotor r;
    disk_init(&r, 0.5, 1e7, 1e3);
    core_model *model = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&r.u, &model, &err), CORE_OK);
    if (!model)
        return;
    double w = 10;
    size_t bad = core_model_n_dof(model), ok = 0;
    core_frf *f = NULL;
    T_CHECK_EQ(core_frf_create(model, 0, &w, 1, ok, &bad, 1, &f, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "outputs");
    T_CHECK(f == NULL);
    core_model_destroy(model);
}

/* The banded solve on a flexible 30-element shaft (128 DOFs, anisotropic cross-coupled bearings,
 * 60 rad/s; with support, the lower bearing on a bracket: two DOFs more, numbered last by
 * core_model_assemble and beside the journal in the band order the solve uses): its backward
 * error ||A h - e_in|| / (||A|| ||h||) is at rounding level, and it agrees with a dense LAPACK
 * solve done here, in core_model_assemble's order, to the conditioning (~1e8 eps). */
static void banded_vs_dense(int support)
{
    disk_rotor r;
    disk_init(&r, 0.35, 3e7, 1e4);
    r.s.elements = 30;
    r.s.rho = 7800;
    r.br[1].coef.k[1][1] = 6e7;
    r.br[1].coef.k[0][1] = 2e7;
    r.br[1].coef.k[1][0] = -2e7;
    if (support) {
        r.br[1].has_support = 1;
        r.br[1].support_k[0][0] = 5e7;
        r.br[1].support_k[1][1] = 8e7;
        r.br[1].support_c[0][0] = r.br[1].support_c[1][1] = 3e4;
        r.br[1].support_m = 400;
    }
    core_model *model = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&r.u, &model, &err), CORE_OK);
    if (!model)
        return;
    size_t n = core_model_n_dof(model), nn = n * n;
    size_t in = core_dof(core_model_body_node(model, 0), CORE_DOF_Y);
    double w[2] = {90, 700}, om = 60;
    core_frf *f = NULL;
    double *mat = core_malloc(4 * nn * sizeof *mat);
    double complex *a = core_malloc(nn * sizeof *a), *x = core_malloc(n * sizeof *x);
    lapack_int *ipiv = core_malloc(n * sizeof *ipiv);
    size_t *outs = core_malloc(n * sizeof *outs);
    for (size_t i = 0; outs && i < n; i++)
        outs[i] = i;
    T_CHECK_EQ(n, 128 + (support ? 2u : 0u)); /* 32 nodes: the disk between element ends */
    T_CHECK_EQ(core_frf_create(model, om, w, 2, in, outs, n, &f, &err), CORE_OK);
    if (f && mat && a && x && ipiv &&
        core_model_assemble(model, om, mat, mat + nn, mat + 2 * nn, mat + 3 * nn, &err) ==
            CORE_OK) {
        T_CHECK_EQ(core_frf_run_range(f, 0, 2, NULL, NULL, &err), CORE_OK);
        for (size_t k = 0; k < 2; k++) {
            for (size_t e = 0; e < nn; e++)
                a[e] = mat[3 * nn + e] - w[k] * w[k] * mat[e] +
                       I * w[k] * (mat[nn + e] + om * mat[2 * nn + e]);
            double anorm = 0, hnorm = 0, res = 0;
            for (size_t i = 0; i < n; i++) {
                double complex ri = i == in ? -1.0 : 0.0;
                double row = 0;
                for (size_t j = 0; j < n; j++) {
                    ri += a[i + j * n] * core_frf_h(f, k, j);
                    row += cabs(a[i + j * n]);
                }
                anorm = fmax(anorm, row);
                hnorm = fmax(hnorm, cabs(core_frf_h(f, k, i)));
                res = fmax(res, cabs(ri));
            }
            T_CHECK(res <= 1e-13 * anorm * hnorm);
            memset(x, 0, n * sizeof *x);
            x[in] = 1;
            T_CHECK_EQ(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, a, (lapack_int)n, ipiv, x,
                                     (lapack_int)n),
                       0);
            for (size_t o = 0; o < n; o += 5)
                T_CHECK_REL(cabs(core_frf_h(f, k, o) - x[o]) / hnorm, 0, 1e-7);
        }
    }
    core_free(outs);
    core_free(mat);
    core_free(a);
    core_free(x);
    core_free(ipiv);
    core_frf_destroy(f);
    core_model_destroy(model);
}

T_TEST(frf_banded_matches_dense)
{
    banded_vs_dense(0);
    banded_vs_dense(1);
}

/* Direct banded H of model into h (nf x no). */
static int frm_direct(const core_model *m,
                      double om,
                      const double *w,
                      size_t nf,
                      size_t in,
                      const size_t *outs,
                      size_t no,
                      double complex *h)
{
    core_frf *f = NULL;
    core_err err;
    core_err_clear(&err);
    int ok = core_frf_create(m, om, w, nf, in, outs, no, &f, &err) == CORE_OK &&
             core_frf_run_range(f, 0, nf, NULL, NULL, &err) == CORE_OK;
    for (size_t i = 0; ok && i < nf; i++)
        for (size_t o = 0; o < no; o++)
            h[i * no + o] = core_frf_h(f, i, o);
    core_frf_destroy(f);
    return ok;
}

/* Modal superposition (core_frf_modal) on the disk rotor with a steel shaft (rho 7800: the
 * massless shaft of the closed form leaves M singular, which the modal form refuses, naming
 * "mass"), anisotropic cross-coupled bearings, gyroscopics at 60 rad/s: all 2n roots equal the
 * direct solve to 1e-8, and the closed form's massless model is refused. */
T_TEST(frf_modal_all_modes_rigid_disk)
{
    disk_rotor r;
    disk_init(&r, 0.5, 4e7, 2e4);
    core_model *model = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&r.u, &model, &err), CORE_OK);
    double w[5] = {0, 50, 300, 400, 2000};
    double complex h[10];
    size_t dn = model ? core_model_body_node(model, 0) : 0;
    size_t outs[2] = {core_dof(dn, CORE_DOF_X), core_dof(dn, CORE_DOF_Y)};
    if (model)
        T_CHECK_EQ(core_frf_modal(model, 30, w, 5, outs[0], outs, 2, 0, 0, h, NULL, &err),
                   CORE_E_SINGULAR);
    T_CHECK_STR(err.where, "mass");
    core_model_destroy(model);
    r.s.rho = 7800;
    r.br[1].coef.k[1][1] = 6e7;
    r.br[1].coef.k[0][1] = 2e7;
    r.br[1].coef.k[1][0] = -2e7;
    model = NULL;
    T_CHECK_EQ(core_model_create(&r.u, &model, &err), CORE_OK);
    if (!model)
        return;
    double complex d[10];
    size_t used = 0;
    T_CHECK(frm_direct(model, 60, w, 5, outs[0], outs, 2, d));
    T_CHECK_EQ(core_frf_modal(model, 60, w, 5, outs[0], outs, 2, 0, 0, h, &used, &err), CORE_OK);
    T_CHECK_EQ(used, 2 * core_model_n_dof(model));
    T_CHECK_REL(core_frf_error(h, d, 5, 2), 0, 1e-8);
    T_CHECK(cabs(d[1 * 2 + 1]) > 1e-3 * cabs(d[1 * 2 + 0])); /* cross-coupling is exercised */
    core_model_destroy(model);
}

/* The 45 MW example (cross-coupled guide bearings) at its rated speed, 125 rpm, gyroscopics
 * on, 200 frequencies 0.1 ... 20 Hz at the runner and the upper guide: all roots equal the
 * direct solve to 1e-8; the truncated sums' errors fall with the number of roots kept, the
 * static residual makes them smaller (from 16 roots on) and reaches 1e-8 with fewer roots
 * than the plain truncation (docs/frf.md has the numbers). */
T_TEST(frf_modal_45mw_rated)
{
    core_model *model = eb_model("../../examples/kaplan_45mw.json", 1);
    T_CHECK(model != NULL);
    if (!model)
        return;
    enum { NF = 200, NO = 2 };
    double w[NF];
    for (size_t i = 0; i < NF; i++)
        w[i] = 2 * PI * (0.1 + 19.9 * (double)i / (NF - 1));
    size_t tn = core_model_turbine_node(model);
    size_t in = core_dof(tn, CORE_DOF_X);
    size_t outs[NO] = {in, core_dof(core_model_bearing_node(model, 0), CORE_DOF_Y)};
    double complex *d = core_malloc(2 * NF * NO * sizeof *d), *h = d + NF * NO;
    core_err err;
    core_err_clear(&err);
    if (d && frm_direct(model, 125 * PI / 30, w, NF, in, outs, NO, d)) {
        size_t n2 = 2 * core_model_n_dof(model), used = 0;
        T_CHECK_EQ(core_frf_modal(model, 125 * PI / 30, w, NF, in, outs, NO, 0, 0, h, &used, &err),
                   CORE_OK);
        T_CHECK_EQ(used, n2);
        T_CHECK_REL(core_frf_error(h, d, NF, NO), 0, 1e-8);
        double prev[2] = {INFINITY, INFINITY};
        size_t reach[2] = {0, 0}; /* fewest roots kept (of those tried) with error <= 1e-8 */
        for (size_t nm = 8; nm < n2; nm *= 2) {
            double e[2];
            for (int resid = 0; resid < 2; resid++) {
                T_CHECK_EQ(core_frf_modal(model, 125 * PI / 30, w, NF, in, outs, NO, nm, resid, h,
                                          &used, &err),
                           CORE_OK);
                e[resid] = core_frf_error(h, d, NF, NO);
                printf("# frf modal 45 MW: %zu of %zu roots, residual %d: error %.3g\n", used, n2,
                       resid, e[resid]);
                T_CHECK(e[resid] < prev[resid]);
                prev[resid] = e[resid];
                if (e[resid] <= 1e-8 && !reach[resid])
                    reach[resid] = used;
            }
            /* with the lowest 8 roots only, the static residual's high-frequency error is of the
             * order of the truncation's; from 16 on it corrects */
            if (nm >= 16)
                T_CHECK(e[1] < 0.5 * e[0]);
        }
        /* the residual reaches 1e-8 with fewer roots than the plain truncation */
        T_CHECK(reach[1] > 0 && (reach[0] == 0 || reach[1] < reach[0]));
    }
    core_free(d);
    core_model_destroy(model);
}

/* Export / import of a frequency's responses (api/chunk_blob.c moves ranges between
 * processes): an FRF whose every frequency is imported from another's export holds the rigid
 * disk's closed form; a frequency out of range or another output count is refused and writes
 * nothing. */
T_TEST(frf_export_import_freq)
{
    disk_rotor r;
    const double kb = 4e7, cb = 2e4, m = 800;
    disk_init(&r, 0.5, kb, cb);
    core_model *model = NULL;
    T_CHECK_EQ(core_model_create(&r.u, &model, NULL), CORE_OK);
    if (!model)
        return;
    size_t dn = core_model_body_node(model, 0);
    double w[3] = {50, 300, 2000};
    size_t outs[2] = {core_dof(dn, CORE_DOF_X), core_dof(dn, CORE_DOF_Y)};
    core_frf *f = NULL, *g = NULL;
    T_CHECK_EQ(core_frf_create(model, 30.0, w, 3, outs[0], outs, 2, &f, NULL), CORE_OK);
    T_CHECK_EQ(core_frf_create(model, 30.0, w, 3, outs[0], outs, 2, &g, NULL), CORE_OK);
    if (f && g && core_frf_run_range(f, 0, 3, NULL, NULL, NULL) == CORE_OK) {
        T_CHECK(core_frf_export_freq(f, 3) == NULL);
        T_CHECK_EQ(core_frf_import_freq(g, 3, core_frf_export_freq(f, 0), 2, NULL), CORE_E_DIM);
        T_CHECK_EQ(core_frf_import_freq(g, 0, core_frf_export_freq(f, 0), 1, NULL), CORE_E_DIM);
        T_CHECK(isnan(creal(core_frf_h(g, 0, 0)))); /* untouched: NaN until solved */
        for (size_t i = 0; i < 3; i++)
            T_CHECK_EQ(core_frf_import_freq(g, i, core_frf_export_freq(f, i), 2, NULL), CORE_OK);
        for (size_t i = 0; i < 3; i++) {
            double EI = 2e11 * 3.14159265358979323846 * pow(0.3, 4) / 64.0, a = 0.5;
            double complex z = 1.0 / (1.0 / (kb + I * cb * w[i]) + a * a * a / (3.0 * EI));
            double complex want = 1.0 / (2.0 * z - m * w[i] * w[i]);
            T_CHECK_REL(cabs(core_frf_h(g, i, 0) - want) / cabs(want), 0, 1e-10);
        }
    }
    core_frf_destroy(g);
    core_frf_destroy(f);
    core_model_destroy(model);
}
