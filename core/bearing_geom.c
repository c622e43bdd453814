/* core/bearing_geom.c — geometry + load -> coefficients at a speed (core/bearing_geom.h). */
#include "core/bearing_geom.h"

#include <math.h>
#include <string.h>

#include "core/const.h"
#include "core/mem.h"

#define SHORT_NTHETA 72 /* intervals of the Ocvirk pressure grid (5 deg) */
#define SHORT_NZ     10 /* intervals over the full length */

struct core_bearing_eval {
    core_bearing_geom g;
    core_bearing_plain_ws *plain;
    core_bearing_tilt_ws *tilt;
    int have; /* a successful solve: last is valid */
    core_bearing_result last;
};

void core_bearing_geom_load(const core_bearing_geom *g, double omega, double load[2])
{
    double f = g->load_force;
    if (g->load_exponent != 0.0 && g->load_ref_speed > 0.0)
        f *= pow(omega / g->load_ref_speed, g->load_exponent);
    load[0] = f * cos(g->load_direction);
    load[1] = f * sin(g->load_direction);
}

core_bearing_eval *
core_bearing_eval_create(const core_bearing_geom *g, const core_bearing_opts *opts, core_err *err)
{
    if (!g || !(isfinite(g->min_speed) && g->min_speed > 0) || !isfinite(g->load_force) ||
        g->load_force < 0 || !isfinite(g->load_direction) || !isfinite(g->load_exponent) ||
        !isfinite(g->load_min_force) ||
        (g->load_exponent != 0.0 && !(isfinite(g->load_ref_speed) && g->load_ref_speed > 0))) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "A bearing geometry needs min_speed > 0, a finite load >= 0 and, with a "
                     "speed exponent, a reference speed > 0.");
        return NULL;
    }
    if (g->kind != CORE_BEARING_KIND_PLAIN && g->kind != CORE_BEARING_KIND_TILT) {
        core_err_set(err, CORE_E_INVALID, __func__, "Unknown bearing kind %d.", (int)g->kind);
        return NULL;
    }
    core_bearing_eval *ev = core_calloc(1, sizeof *ev);
    if (!ev) {
        core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory for a bearing evaluator.");
        return NULL;
    }
    ev->g = *g;
    if (g->kind == CORE_BEARING_KIND_PLAIN)
        ev->plain = core_bearing_plain_ws_create(&g->plain, opts, err);
    else
        ev->tilt = core_bearing_tilt_ws_create(&g->tilt, opts, err);
    if (!ev->plain && !ev->tilt) {
        core_free(ev);
        return NULL;
    }
    return ev;
}

void core_bearing_eval_destroy(core_bearing_eval *ev)
{
    if (!ev)
        return;
    core_bearing_plain_ws_destroy(ev->plain);
    core_bearing_tilt_ws_destroy(ev->tilt);
    core_free(ev);
}

core_code core_bearing_eval_solve(core_bearing_eval *ev,
                                  double omega,
                                  int added_mass,
                                  core_bearing_result *out,
                                  int *clamped,
                                  core_err *err)
{
    if (!ev || !out)
        return core_err_set(err, CORE_E_INVALID, __func__, "No evaluator or output.");
    if (!isfinite(omega) || omega < 0)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "The speed must be finite and >= 0 (got %g rad/s).", omega);
    int low = omega < ev->g.min_speed;
    double w = low ? ev->g.min_speed : omega;
    if (clamped)
        *clamped = low;
    double load[2];
    core_bearing_geom_load(&ev->g, w, load);
    return core_bearing_eval_solve_load(ev, omega, load, added_mass, out, clamped, err);
}

core_code core_bearing_eval_solve_load(core_bearing_eval *ev,
                                       double omega,
                                       const double load[2],
                                       int added_mass,
                                       core_bearing_result *out,
                                       int *clamped,
                                       core_err *err)
{
    if (!ev || !out || !load)
        return core_err_set(err, CORE_E_INVALID, __func__, "No evaluator, load or output.");
    if (!isfinite(omega) || omega < 0)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "The speed must be finite and >= 0 (got %g rad/s).", omega);
    int low = omega < ev->g.min_speed;
    double w = low ? ev->g.min_speed : omega;
    if (clamped)
        *clamped = low;
    core_code rc;
    ev->have = 0;
    if (ev->plain) {
        rc = core_bearing_plain_solve(ev->plain, w, load, out, err);
    } else {
        rc = core_bearing_tilt_solve(ev->tilt, w, load, out, err);
        if (rc == CORE_OK && added_mass) {
            /* default frequency set {0.5 .. 1.5} x spin; coef.omega stays the spin */
            rc = core_bearing_tilt_fit(ev->tilt, 0, NULL, &out->coef, err);
        }
    }
    if (rc != CORE_OK)
        return rc;
    out->omega = w;
    ev->last = *out;
    ev->have = 1;
    return CORE_OK;
}

/* ---- adaptive speed tables ----------------------------------------------------------- */

#define TABLE_NV      19 /* interpolated numbers of a result (pack) */
#define TABLE_EXACT   8  /* tables of at most this many rows are solved row by row */
#define TABLE_NODE    1u /* solved[r] bits while building: row r is solved */
#define TABLE_CHECK   2u /* the interval starting at node r is to be checked */
#define TABLE_INTERVS 4  /* coarse intervals: at least this many (their rows a power of 2) */
#define TABLE_FILL    4  /* a failing interval of at most this many rows is solved row by row */
#define TABLE_DENSE   2  /* consecutive coarse intervals solved at every row: solve all rows */

/* The interpolated numbers of a row: C and M enter as C omega and M omega^2 (a film's damping
 * and inertia scale as F / (c omega), F / (c omega^2) times dimensionless functions of the
 * Sommerfeld number: smooth where C itself grows like 1 / omega, at low speed). */
static void pack(const core_bearing_result *r, double v[TABLE_NV])
{
    v[0] = r->ex;
    v[1] = r->ey;
    v[2] = r->eccentricity_ratio;
    v[3] = r->attitude;
    v[4] = r->min_film;
    v[5] = r->max_pressure;
    v[6] = r->power_loss;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            v[7 + 2 * i + j] = r->coef.k[i][j];
            v[11 + 2 * i + j] = r->coef.c[i][j] * r->omega;
            v[15 + 2 * i + j] = r->coef.m[i][j] * r->omega * r->omega;
        }
}

/* Abscissa of row r: log of the speed it is solved at. */
static double table_x(const core_bearing_eval *ev, const double *omega, size_t r)
{
    return log(fmax(omega[r], ev->g.min_speed));
}

/* Row r (not a node) interpolated from the nodes around it in x = log omega: up to two on
 * each side, topped up to four from the side that has more. dst may be &out[r]. */
static void table_interp(const core_bearing_eval *ev,
                         size_t s,
                         size_t e,
                         const double *omega,
                         const unsigned char *flag,
                         const core_bearing_result *out,
                         size_t r,
                         core_bearing_result *dst)
{
    size_t left[4], right[4], nl = 0, nr = 0;
    for (size_t i = r; i-- > s && nl < 4;)
        if (flag[i] & TABLE_NODE)
            left[nl++] = i;
    for (size_t i = r + 1; i <= e && nr < 4; i++)
        if (flag[i] & TABLE_NODE)
            right[nr++] = i;
    size_t take_l = nl < 2 ? nl : 2, take_r = nr < 2 ? nr : 2;
    while (take_l + take_r < 4 && (take_l < nl || take_r < nr)) {
        if (take_l < nl && (take_l <= take_r || take_r == nr))
            take_l++;
        else
            take_r++;
    }
    size_t pt[8], np = 0;
    for (size_t i = 0; i < take_l; i++)
        pt[np++] = left[i];
    for (size_t i = 0; i < take_r; i++)
        pt[np++] = right[i];
    double v[TABLE_NV] = {0}, vi[TABLE_NV], xr = table_x(ev, omega, r);
    for (size_t a = 0; a < np; a++) {
        double l = 1, xa = table_x(ev, omega, pt[a]);
        for (size_t b = 0; b < np; b++)
            if (b != a)
                l *= (xr - table_x(ev, omega, pt[b])) / (xa - table_x(ev, omega, pt[b]));
        pack(&out[pt[a]], vi);
        for (int q = 0; q < TABLE_NV; q++)
            v[q] += l * vi[q];
    }
    double w = fmax(omega[r], ev->g.min_speed);
    memset(dst, 0, sizeof *dst);
    dst->omega = w;
    core_bearing_geom_load(&ev->g, w, dst->load);
    dst->ex = v[0];
    dst->ey = v[1];
    dst->eccentricity_ratio = v[2];
    dst->attitude = v[3];
    dst->min_film = v[4];
    dst->max_pressure = v[5];
    dst->power_loss = v[6];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            dst->coef.k[i][j] = v[7 + 2 * i + j];
            dst->coef.c[i][j] = v[11 + 2 * i + j] / w;
            dst->coef.m[i][j] = v[15 + 2 * i + j] / (w * w);
        }
    dst->coef.omega = w;
}

/* max |a - b| over a 2 x 2 block relative to max |b|; 0 for two zero blocks. */
static double block_err(const double a[2][2], const double b[2][2])
{
    double d = 0, m = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            d = fmax(d, fabs(a[i][j] - b[i][j]));
            m = fmax(m, fabs(b[i][j]));
        }
    return d == 0 ? 0 : (m > 0 ? d / m : INFINITY);
}

static core_code table_solve(core_bearing_eval *ev,
                             size_t r,
                             const double *omega,
                             core_bearing_result *out,
                             unsigned char *clamped,
                             size_t *bad_row,
                             core_err *err)
{
    int cl = 0;
    core_code rc = core_bearing_eval_solve(ev, omega[r], 0, &out[r], &cl, err);
    clamped[r] = (unsigned char)cl;
    if (rc != CORE_OK && bad_row)
        *bad_row = r;
    return rc;
}

/* Check the interval [a, b] between two solved rows at its midpoint and refine it
 * depth-first, left half first, until the checks pass (table rules in the header). */
static core_code table_refine(core_bearing_eval *ev,
                              size_t s,
                              size_t e,
                              size_t a,
                              size_t b,
                              const double *omega,
                              double rtol,
                              core_bearing_result *out,
                              unsigned char *clamped,
                              unsigned char *solved,
                              size_t *bad_row,
                              core_err *err)
{
    core_code rc = CORE_OK;
    solved[a] |= TABLE_CHECK;
    size_t lo = a;
    while (rc == CORE_OK) {
        while (lo < b && !(solved[lo] & TABLE_CHECK))
            lo++;
        if (lo >= b)
            break;
        solved[lo] &= (unsigned char)~TABLE_CHECK;
        size_t hi = lo + 1;
        while (!(solved[hi] & TABLE_NODE))
            hi++;
        if (hi - lo < 2)
            continue;
        size_t mid = lo + (hi - lo) / 2;
        core_bearing_result guess;
        table_interp(ev, s, e, omega, solved, out, mid, &guess);
        rc = table_solve(ev, mid, omega, out, clamped, bad_row, err);
        solved[mid] |= TABLE_NODE;
        if (rc != CORE_OK)
            break;
        double d = fmax(block_err(guess.coef.k, out[mid].coef.k),
                        fmax(block_err(guess.coef.c, out[mid].coef.c),
                             block_err(guess.coef.m, out[mid].coef.m)));
        if (!(d <= rtol) && hi - lo <= TABLE_FILL) {
            /* a short interval that fails: its rows are solved in order (a plain bearing's
             * K has kinks where mesh nodes cavitate: no interpolant passes there) */
            for (size_t r = lo + 1; r < hi && rc == CORE_OK; r++)
                if (!(solved[r] & TABLE_NODE)) {
                    rc = table_solve(ev, r, omega, out, clamped, bad_row, err);
                    solved[r] |= TABLE_NODE;
                }
        } else if (!(d <= rtol)) {
            solved[lo] |= TABLE_CHECK; /* lo stays: [lo, mid] next, then [mid, hi] */
            solved[mid] |= TABLE_CHECK;
        }
    }
    return rc;
}

core_code core_bearing_eval_table(core_bearing_eval *ev,
                                  size_t n,
                                  const double *omega,
                                  double rtol,
                                  core_bearing_result *out,
                                  unsigned char *clamped,
                                  unsigned char *solved,
                                  size_t *bad_row,
                                  core_err *err)
{
    if (!ev || (n > 0 && (!omega || !out || !clamped || !solved)))
        return core_err_set(err, CORE_E_INVALID, __func__, "No evaluator or arrays.");
    for (size_t r = 0; r < n; r++)
        if (!isfinite(omega[r]) || omega[r] < 0 || (r > 0 && !(omega[r] > omega[r - 1])))
            return core_err_set(err, CORE_E_INVALID, __func__,
                                "Table speeds must be finite, >= 0 and strictly ascending (row "
                                "%zu: %g rad/s).",
                                r, omega[r]);
    if (n == 0)
        return CORE_OK;
    memset(solved, 0, n);
    /* rows below min_speed share the film state at min_speed: the last of them is solved */
    size_t s = 0;
    while (s + 1 < n && omega[s + 1] < ev->g.min_speed)
        s++;
    size_t m = n - s; /* rows of the interpolation domain [s, n - 1] */
    core_code rc = CORE_OK;
    /* plain bearings are solved at every row: the short model is a closed form (cheap), and
     * the finite model's 360 deg film always cavitates, so its K has a kink wherever a mesh
     * node changes state (a few per rpm): no interpolant gets within rtol there */
    if (!(rtol > 0) || m <= TABLE_EXACT || ev->plain) {
        for (size_t r = s; r < n && rc == CORE_OK; r++) {
            rc = table_solve(ev, r, omega, out, clamped, bad_row, err);
            solved[r] = 1;
        }
    } else {
        size_t e = n - 1, stride = 1;
        while (stride * 2 * TABLE_INTERVS <= m - 1)
            stride *= 2;
        /* coarse nodes s, s + stride, ... and e, solved in ascending order; the interval
         * before the last one solved is then refined depth-first (its midpoint check has
         * two solved nodes on each side), so every solve stays near the previous one */
        size_t prev = s, cur = s, dense = 0;
        rc = table_solve(ev, s, omega, out, clamped, bad_row, err);
        solved[s] = TABLE_NODE;
        while (rc == CORE_OK && cur < e && dense < TABLE_DENSE) {
            size_t next = cur + stride < e ? cur + stride : e;
            rc = table_solve(ev, next, omega, out, clamped, bad_row, err);
            solved[next] = TABLE_NODE;
            if (rc == CORE_OK && cur > prev) {
                rc = table_refine(ev, s, e, prev, cur, omega, rtol, out, clamped, solved, bad_row,
                                  err);
                size_t interpolated = 0;
                for (size_t r = prev + 1; r < cur; r++)
                    interpolated += !(solved[r] & TABLE_NODE);
                dense = interpolated == 0 ? dense + 1 : 0;
            }
            prev = cur;
            cur = next;
        }
        if (rc == CORE_OK && dense >= TABLE_DENSE) {
            /* intervals in a row needed every row: the curve is not smooth at the row
             * spacing (a plain bearing's K has kinks where mesh nodes cavitate), so the rest
             * is solved row by row in ascending order, the solvers' cheapest */
            for (size_t r = prev + 1; r <= e && rc == CORE_OK; r++)
                if (!(solved[r] & TABLE_NODE)) {
                    rc = table_solve(ev, r, omega, out, clamped, bad_row, err);
                    solved[r] |= TABLE_NODE;
                }
        } else if (rc == CORE_OK && cur > prev) {
            rc = table_refine(ev, s, e, prev, cur, omega, rtol, out, clamped, solved, bad_row, err);
        }
        for (size_t r = s; r <= e && rc == CORE_OK; r++)
            if (!(solved[r] & TABLE_NODE)) {
                table_interp(ev, s, e, omega, solved, out, r, &out[r]);
                clamped[r] = 0;
            }
        for (size_t r = s; r <= e; r++)
            solved[r] = (unsigned char)((solved[r] & TABLE_NODE) != 0);
    }
    if (rc != CORE_OK)
        return rc;
    for (size_t r = 0; r < s; r++) { /* the same film state as the solved clamped row */
        out[r] = out[s];
        clamped[r] = 1;
        solved[r] = 0;
    }
    return CORE_OK;
}

size_t core_bearing_eval_n_films(const core_bearing_eval *ev)
{
    if (!ev)
        return 0;
    if (ev->tilt)
        return ev->g.tilt.pads;
    size_t n = core_bearing_plain_n_films(ev->plain);
    return n ? n : 1;
}

/* Ocvirk's short-bearing pressure on a full-circle grid (see the header). */
static core_code short_pressure(const core_bearing_eval *ev,
                                double *out,
                                size_t ld,
                                size_t *n_theta_nodes,
                                size_t *n_z_nodes,
                                double *theta0,
                                double *arc,
                                core_err *err)
{
    size_t nt = SHORT_NTHETA + 1, nz = SHORT_NZ + 1;
    if (n_theta_nodes)
        *n_theta_nodes = nt;
    if (n_z_nodes)
        *n_z_nodes = nz;
    if (theta0)
        *theta0 = 0;
    if (arc)
        *arc = 2 * CORE_PI;
    if (!out)
        return CORE_OK;
    if (ld < nt)
        return core_err_set(err, CORE_E_DIM, __func__, "ld %zu < %zu", ld, nt);
    const core_plain_geom *p = &ev->g.plain;
    const core_bearing_result *r = &ev->last;
    double L = p->length, c = p->clearance;
    for (size_t j = 0; j < nz; j++) {
        double z = -0.5 * L + L * (double)j / (double)SHORT_NZ;
        double axial = 0.25 * L * L - z * z;
        if (j == 0 || j + 1 == nz)
            axial = 0; /* exactly zero at the ends */
        for (size_t i = 0; i < nt; i++) {
            double th = 2 * CORE_PI * (double)i / (double)SHORT_NTHETA;
            double h = c - r->ex * cos(th) - r->ey * sin(th);
            double dh = r->ex * sin(th) - r->ey * cos(th);
            double v = 3 * p->viscosity * r->omega * axial * (-dh) / (h * h * h);
            out[i + j * ld] = v > 0 ? v : 0;
        }
    }
    return CORE_OK;
}

core_code core_bearing_eval_pressure(const core_bearing_eval *ev,
                                     size_t f,
                                     double *out,
                                     size_t ld,
                                     size_t *n_theta_nodes,
                                     size_t *n_z_nodes,
                                     double *theta0,
                                     double *arc,
                                     core_err *err)
{
    if (!ev || !ev->have)
        return core_err_set(err, CORE_E_INVALID, __func__, "No solution to take a pressure from.");
    if (f >= core_bearing_eval_n_films(ev))
        return core_err_set(err, CORE_E_INVALID, __func__, "Film %zu does not exist.", f);
    if (ev->tilt)
        return core_bearing_tilt_pressure(ev->tilt, f, out, ld, n_theta_nodes, n_z_nodes, theta0,
                                          arc, err);
    if (ev->g.plain.model == CORE_PLAIN_SHORT)
        return short_pressure(ev, out, ld, n_theta_nodes, n_z_nodes, theta0, arc, err);
    return core_bearing_plain_pressure(ev->plain, f, out, ld, n_theta_nodes, n_z_nodes, theta0, arc,
                                       err);
}
