/* tests/core/test_bearing_table.c — adaptive speed tables (core_bearing_eval_table,
 * core/bearing_geom.h): the fast path against the exact path (every speed solved in
 * ascending order, as core_bearing_eval_solve row by row), to the stated tolerance
 * CORE_BEARING_TABLE_RTOL of the largest |K_ij| (|C_ij|) at each speed, and its error paths.
 *
 * Bearings: the three guide bearings of examples/kaplan_45mw_computed_bearings.json (an
 * 8-pad and a 12-pad tilting-pad bearing and a finite plain bearing) over the speeds of
 * examples/requests/kaplan_45mw_campbell.json (0 ... 250 rpm, 101 speeds; min speed 5 % of
 * the rated 125 rpm). */
#include <math.h>
#include <string.h>

#include "core/bearing_geom.h"
#include "core/mem.h"
#include "tests/t.h"

#define BT_PI   3.14159265358979323846
#define BT_RPM  (BT_PI / 30)
#define BT_ROWS 101

static core_bearing_geom bt_upper(void)
{
    core_bearing_geom g;
    memset(&g, 0, sizeof g);
    g.kind = CORE_BEARING_KIND_TILT;
    core_tilt_geom t = {1.0, 0.2, 3.5e-4, 0.028, 8, 38 * BT_PI / 180, 0.6, 0.3, 22.5 * BT_PI / 180,
                        0.0, 0};
    g.tilt = t;
    g.load_force = 10000;
    g.load_direction = 0;
    g.min_speed = 0.05 * 125 * BT_RPM;
    return g;
}

static core_bearing_geom bt_lower(void)
{
    core_bearing_geom g = bt_upper();
    core_tilt_geom t = {1.2, 0.3, 3e-4, 0.028, 12, 24 * BT_PI / 180, 0.6, 0.3, 15 * BT_PI / 180,
                        0.0, 0};
    g.tilt = t;
    g.load_force = 15000;
    g.load_direction = BT_PI;
    return g;
}

static core_bearing_geom bt_turbine(void)
{
    core_bearing_geom g = bt_upper();
    g.kind = CORE_BEARING_KIND_PLAIN;
    core_plain_geom p = {CORE_PLAIN_FINITE, 0.85, 0.45, 4e-4, 0.028, 0, 0, 0};
    g.plain = p;
    g.load_force = 70000;
    g.load_direction = 0;
    return g;
}

/* max |a - b| / max |b| over a 2 x 2 block */
static double bt_err(const double a[2][2], const double b[2][2])
{
    double d = 0, m = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            d = fmax(d, fabs(a[i][j] - b[i][j]));
            m = fmax(m, fabs(b[i][j]));
        }
    return d / m;
}

typedef struct bt_run {
    core_bearing_result res[BT_ROWS];
    unsigned char clamped[BT_ROWS], solved[BT_ROWS];
} bt_run;

/* The fast table of g against the exact one; returns the number of solved rows. */
static size_t bt_compare(const core_bearing_geom *g, size_t n, double top_rpm)
{
    bt_run exact, fast;
    double omega[BT_ROWS];
    for (size_t r = 0; r < n; r++)
        omega[r] = top_rpm * BT_RPM * (double)r / (double)(n - 1);
    core_err err;
    core_err_clear(&err);
    core_bearing_eval *ev = core_bearing_eval_create(g, NULL, &err);
    T_CHECK(ev != NULL);
    T_CHECK_EQ(core_bearing_eval_table(ev, n, omega, 0, exact.res, exact.clamped, exact.solved,
                                       NULL, &err),
               CORE_OK);
    core_bearing_eval_destroy(ev);
    ev = core_bearing_eval_create(g, NULL, &err);
    T_CHECK_EQ(core_bearing_eval_table(ev, n, omega, CORE_BEARING_TABLE_RTOL, fast.res,
                                       fast.clamped, fast.solved, NULL, &err),
               CORE_OK);
    core_bearing_eval_destroy(ev);
    size_t n_solved = 0;
    double worst = 0;
    for (size_t r = 0; r < n; r++) {
        n_solved += fast.solved[r];
        T_CHECK_EQ(fast.clamped[r], exact.clamped[r]);
        T_CHECK_EQ(fast.clamped[r], omega[r] < g->min_speed);
        worst = fmax(worst, fmax(bt_err(fast.res[r].coef.k, exact.res[r].coef.k),
                                 bt_err(fast.res[r].coef.c, exact.res[r].coef.c)));
        T_CHECK_REL(fast.res[r].eccentricity_ratio, exact.res[r].eccentricity_ratio, 1e-3);
        T_CHECK_REL(fast.res[r].omega, fmax(omega[r], g->min_speed), 1e-15);
        T_CHECK_REL(fast.res[r].load[0], exact.res[r].load[0], 1e-15);
    }
    /* the stated tolerance, at every row (the checks were made only at interval midpoints) */
    T_CHECK(worst <= CORE_BEARING_TABLE_RTOL);
    /* exact path: every row above min_speed and the last clamped one solved */
    size_t n_exact = 0;
    for (size_t r = 0; r < n; r++)
        n_exact += exact.solved[r];
    T_CHECK_EQ(n_exact, n - (size_t)(g->min_speed / (top_rpm * BT_RPM / (double)(n - 1))));
    return n_solved;
}

T_TEST(bearingtable_tilting_pads_match_exact)
{
    core_bearing_geom up = bt_upper(), lo = bt_lower();
    size_t s_up = bt_compare(&up, BT_ROWS, 250);
    size_t s_lo = bt_compare(&lo, BT_ROWS, 250);
    /* smooth in speed: well under half the rows need a film solve */
    T_CHECK(s_up < BT_ROWS / 2);
    T_CHECK(s_lo < BT_ROWS / 2);
}

T_TEST(bearingtable_plain_bearing_match_exact)
{
    /* the finite-difference K of a plain bearing has kinks where mesh nodes cavitate: the
     * table solves every row (rows 0, 1 are below min_speed: row 1 solved, row 0 copied) */
    core_bearing_geom tu = bt_turbine();
    size_t s = bt_compare(&tu, 41, 247);
    T_CHECK_EQ(s, 40);
}

T_TEST(bearingtable_paths_and_errors)
{
    core_bearing_geom up = bt_upper();
    core_err err;
    core_err_clear(&err);
    core_bearing_eval *ev = core_bearing_eval_create(&up, NULL, &err);
    core_bearing_result res[12];
    unsigned char cl[12], so[12];
    double om[12];
    for (int r = 0; r < 12; r++)
        om[r] = (2.385 + 10.3 * r) * BT_RPM;
    size_t bad = 77;
    T_CHECK_EQ(core_bearing_eval_table(ev, 0, NULL, 1e-4, NULL, NULL, NULL, &bad, &err), CORE_OK);
    T_CHECK_EQ(core_bearing_eval_table(NULL, 3, om, 1e-4, res, cl, so, &bad, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_eval_table(ev, 3, om, 1e-4, res, NULL, so, &bad, &err), CORE_E_INVALID);
    double down[3] = {om[2], om[1], om[0]};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_eval_table(ev, 3, down, 1e-4, res, cl, so, &bad, &err), CORE_E_INVALID);
    T_CHECK(strstr(err.detail, "ascending") != NULL);
    double nan_row[2] = {om[0], NAN};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_eval_table(ev, 2, nan_row, 1e-4, res, cl, so, &bad, &err),
               CORE_E_INVALID);
    /* at most 8 rows (above min_speed): every row solved; the rows below share one solve */
    double few[8] = {0,           1.5 * BT_RPM, 3 * BT_RPM,   50 * BT_RPM,
                     75 * BT_RPM, 100 * BT_RPM, 125 * BT_RPM, 150 * BT_RPM};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_eval_table(ev, 8, few, 1e-4, res, cl, so, &bad, &err), CORE_OK);
    for (int r = 0; r < 8; r++) {
        T_CHECK_EQ(cl[r], r < 3);
        T_CHECK_EQ(so[r], r >= 2);
    }
    T_CHECK_REL(res[0].coef.k[0][0], res[2].coef.k[0][0], 0);
    T_CHECK_REL(res[0].omega, up.min_speed, 1e-15);
    core_bearing_eval_destroy(ev);

    /* a tolerance no interpolant meets: the first coarse interval needs every row, then
     * every row is solved (row 0, below min_speed, solved there and clamped) */
    {
        core_bearing_result big[40];
        unsigned char bcl[40], bso[40];
        double bom[40];
        for (int r = 0; r < 40; r++)
            bom[r] = (4.85 + 6.15 * r) * BT_RPM;
        ev = core_bearing_eval_create(&up, NULL, &err);
        core_err_clear(&err);
        T_CHECK_EQ(core_bearing_eval_table(ev, 40, bom, 1e-14, big, bcl, bso, &bad, &err), CORE_OK);
        size_t ns = 0;
        for (int r = 0; r < 40; r++)
            ns += bso[r];
        T_CHECK_EQ(ns, 40);
        T_CHECK_EQ(bcl[0], 1);
        T_CHECK_EQ(bcl[1], 0);
        core_bearing_eval_destroy(ev);
    }

    /* a load the film cannot carry: the solver's code and the failing row */
    core_bearing_geom crushed = bt_turbine();
    crushed.load_force = 7e10;
    ev = core_bearing_eval_create(&crushed, NULL, &err);
    core_err_clear(&err);
    bad = 77;
    core_code rc = core_bearing_eval_table(ev, 12, om, 1e-4, res, cl, so, &bad, &err);
    T_CHECK(rc != CORE_OK && rc != CORE_E_INVALID);
    T_CHECK_EQ(bad, 0);
    core_bearing_eval_destroy(ev);

    /* the short model (closed form) is solved at every row */
    core_bearing_geom sh = bt_turbine();
    sh.plain.model = CORE_PLAIN_SHORT;
    ev = core_bearing_eval_create(&sh, NULL, &err);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_eval_table(ev, 12, om, 1e-4, res, cl, so, &bad, &err), CORE_OK);
    for (int r = 0; r < 12; r++)
        T_CHECK_EQ(so[r], 1);
    core_bearing_eval_destroy(ev);
}

/* core_film_track: the warm-start extrapolation is exact for a quadratic (three points) and a
 * linear (two points) path in log omega, and declines outside its range. */
T_TEST(bearingtable_track_extrapolation)
{
    core_film_track t;
    memset(&t, 0, sizeof t);
    double X = 0.4385, Y = -0.1215;
    T_CHECK_EQ(core_film_track_predict(&t, 10.0, 1.0, &X, &Y), 0);
    /* X = 0.31 + 0.02 s - 0.003 s^2, Y = -0.05 + 0.011 s, s = log omega */
    double om[4] = {12.5, 14.25, 16.0, 17.1};
    for (int i = 0; i < 2; i++) {
        double s = log(om[i]);
        core_film_track_push(&t, om[i], 0.31 + 0.02 * s - 0.003 * s * s, -0.05 + 0.011 * s);
    }
    double s3 = log(om[2]);
    T_CHECK_EQ(core_film_track_predict(&t, om[2], 1.0, &X, &Y), 1);
    T_CHECK_REL(Y, -0.05 + 0.011 * s3, 1e-12); /* linear through two: exact for Y */
    core_film_track_push(&t, om[2], 0.31 + 0.02 * s3 - 0.003 * s3 * s3, -0.05 + 0.011 * s3);
    double s4 = log(om[3]);
    T_CHECK_EQ(core_film_track_predict(&t, om[3], 1.0, &X, &Y), 1);
    T_CHECK_REL(X, 0.31 + 0.02 * s4 - 0.003 * s4 * s4, 1e-12);
    T_CHECK_REL(Y, -0.05 + 0.011 * s4, 1e-12);
    X = Y = 7.0;
    T_CHECK_EQ(core_film_track_predict(&t, 15.0, 1.0, &X, &Y), 0);  /* not beyond the newest */
    T_CHECK_EQ(core_film_track_predict(&t, 40.0, 1.0, &X, &Y), 0);  /* more than two steps on */
    T_CHECK_EQ(core_film_track_predict(&t, 17.1, 0.01, &X, &Y), 0); /* outside r_max */
    T_CHECK_REL(X, 7.0, 0);
    /* a speed not above the newest starts a new history; a fourth point drops the oldest */
    core_film_track_push(&t, 11.0, 0.2, 0.1);
    T_CHECK_EQ(t.n, 1);
    core_film_track_push(&t, 12.0, 0.2, 0.1);
    core_film_track_push(&t, 13.0, 0.2, 0.1);
    core_film_track_push(&t, 14.0, 0.2, 0.1);
    T_CHECK_EQ(t.n, 3);
    T_CHECK_REL(t.x[0], log(12.0), 1e-15);
}
