/* core/ump_nl.c — nonlinear magnetic pull of the generator rim (MODEL §5; D 6-8). */
#include "core/ump_nl.h"
#include "core/const.h"

#include <math.h>
#include <stddef.h>

enum { MAX_SINGULAR = 4 };

void core_ump_nl_params_from_generator(const core_generator *g, core_ump_nl_params *out)
{
    out->height = g->rim_height;
    out->offset = g->rim_offset;
    out->air_gap = g->air_gap;
    out->ke = g->k_radial;
    out->kt = g->k_tangential;
    out->law = g->law;
    out->n_gauss = 0;
    out->rho_min = 0.0;
    out->max_panels = 0;
}

/* Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n (the three-term
 * recurrence; initial guesses of Tricomi's asymptotic form, accurate enough for n <= 64). */
static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < (n + 1) / 2; i++) {
        double z = cos(CORE_PI * (i + 0.75) / (n + 0.5));
        double dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        /* recompute the derivative at the converged root for the weight */
        {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
        }
        double wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if (n % 2 == 1)
        x[n / 2] = 0.0; /* exact centre node */
}

core_code core_ump_nl_init(core_ump_nl *nl, const core_ump_nl_params *par, core_err *err)
{
    const char *where = "core_ump_nl_init";
    core_ump_nl_params p = *par;
    if (p.n_gauss == 0)
        p.n_gauss = CORE_UMP_NL_GAUSS_DEFAULT;
    if (p.rho_min == 0.0)
        p.rho_min = CORE_UMP_NL_RHO_DEFAULT;
    if (p.max_panels == 0)
        p.max_panels = CORE_UMP_NL_PANELS_DEFAULT;
    if (!isfinite(p.height) || p.height < 0.0)
        return core_err_set(err, CORE_E_INVALID, where, "rim height must be finite and >= 0");
    if (!isfinite(p.air_gap) || p.air_gap <= 0.0)
        return core_err_set(err, CORE_E_INVALID, where, "air gap must be finite and > 0");
    if (!isfinite(p.offset) || !isfinite(p.ke) || !isfinite(p.kt))
        return core_err_set(err, CORE_E_INVALID, where,
                            "rim offset and pull stiffnesses must be finite");
    if (p.law != CORE_UMP_RADIAL && p.law != CORE_UMP_COMPONENTWISE)
        return core_err_set(err, CORE_E_INVALID, where, "unknown magnetic pull law %d", (int)p.law);
    if (p.n_gauss < 1 || p.n_gauss > CORE_UMP_NL_GAUSS_MAX)
        return core_err_set(err, CORE_E_INVALID, where, "n_gauss %d outside 1 ... %d", p.n_gauss,
                            (int)CORE_UMP_NL_GAUSS_MAX);
    if (!(p.rho_min > 1.0) || !isfinite(p.rho_min))
        return core_err_set(err, CORE_E_INVALID, where, "rho_min must be finite and > 1");
    if (p.max_panels < 1 || p.max_panels > CORE_UMP_NL_PANELS_MAX)
        return core_err_set(err, CORE_E_INVALID, where, "max_panels %d outside 1 ... %d",
                            p.max_panels, (int)CORE_UMP_NL_PANELS_MAX);
    nl->p = p;
    for (int i = 0; i < CORE_UMP_NL_GAUSS_MAX; i++) {
        nl->gx[i] = 0.0;
        nl->gw[i] = 0.0;
    }
    gauss_legendre(p.n_gauss, nl->gx, nl->gw);
    return CORE_OK;
}

static double ratio_sq(const core_ump_nl *nl, const double u[4], double xi)
{
    double u1 = u[0] + u[3] * xi, u2 = u[1] - u[2] * xi, d = nl->p.air_gap;
    return (u1 * u1 + u2 * u2) / (d * d);
}

double core_ump_nl_ratio(const core_ump_nl *nl, const double u[4], double xi)
{
    return sqrt(ratio_sq(nl, u, xi));
}

double core_ump_nl_pull(double ke, double air_gap, double eps)
{
    if (eps >= 1.0)
        return INFINITY;
    double s = 1.0 - eps * eps;
    return ke * air_gap * eps / (s * sqrt(s));
}

/* Slice load F (N/m times h, i.e. per unit of xi/h) and its derivative D = dF/dur at ur.
 * Radial part ke (a1 u1, a2 u2), tangential part kT (b2 u2, -b1 u1) (the radial one turned
 * by -90 degrees and scaled by kT / ke, thesis §2.2: ke replaced by kT, ur_i by the other
 * component), with a_i = b_i = g(|ur|/dR) (radial law) or a_i = b_i = g(ur_i/dR)
 * (componentwise); d(u_i a_i)/du_j = a_i delta_ij + u_i da_i/du_j. */
static void slice(const core_ump_nl_params *p, double u1, double u2, double F[2], double D[4])
{
    double d2 = p->air_gap * p->air_gap, g1, g2, h11, h12, h21, h22; /* h_ij = d g_i / d u_j */
    if (p->law == CORE_UMP_RADIAL) {
        double om = 1.0 - (u1 * u1 + u2 * u2) / d2; /* > 0: contact is excluded earlier */
        double g = 1.0 / (om * sqrt(om));           /* (1 - s)^(-3/2) */
        double g5 = 3.0 * g / (om * d2);            /* 3 (1 - s)^(-5/2) / dR^2 */
        g1 = g2 = g;
        h11 = h21 = g5 * u1;
        h12 = h22 = g5 * u2;
    } else {
        double o1 = 1.0 - u1 * u1 / d2, o2 = 1.0 - u2 * u2 / d2;
        g1 = 1.0 / (o1 * sqrt(o1));
        g2 = 1.0 / (o2 * sqrt(o2));
        h11 = 3.0 * g1 * u1 / (o1 * d2);
        h22 = 3.0 * g2 * u2 / (o2 * d2);
        h12 = h21 = 0.0;
    }
    double ke = p->ke, kt = p->kt;
    F[0] = ke * u1 * g1 + kt * u2 * g2;
    F[1] = ke * u2 * g2 - kt * u1 * g1;
    D[0] = ke * (g1 + u1 * h11) + kt * u2 * h21; /* dF1/du1 */
    D[1] = ke * u2 * h21 - kt * (g1 + u1 * h11); /* dF2/du1 */
    D[2] = ke * u1 * h12 + kt * (g2 + u2 * h22); /* dF1/du2 */
    D[3] = ke * (g2 + u2 * h22) - kt * u1 * h12; /* dF2/du2 */
}

/* Weighted sums of one quadrature: f = sum w B^T F, and the moments sum w xi^k D (k = 0, 1,
 * 2) from which jac = sum w B^T D B is formed once (B = [[1, 0, 0, xi], [0, 1, -xi, 0]]), so a
 * Gauss point costs 16 multiply-adds instead of the 64 of the full 4 x 4 product. */
typedef struct sums {
    double f[4];
    double d0[4], d1[4], d2[4]; /* sum w D, sum w xi D, sum w xi^2 D (D column-major 2 x 2) */
} sums;

static void accumulate(double w, double xi, const double F[2], const double D[4], sums *s)
{
    s->f[0] += w * F[0];
    s->f[1] += w * F[1];
    s->f[2] -= w * xi * F[1];
    s->f[3] += w * xi * F[0];
    double w1 = w * xi, w2 = w1 * xi;
    for (int i = 0; i < 4; i++) {
        s->d0[i] += w * D[i];
        s->d1[i] += w1 * D[i];
        s->d2[i] += w2 * D[i];
    }
}

/* jac = sum w B^T D B from the moments: with D = [[a, c], [b, d]] (a = D(0,0), b = D(1,0),
 * c = D(0,1), d = D(1,1)) the columns of B^T D B are (a, b, -xi b, xi a), (c, d, -xi d, xi c),
 * -xi (c, d, -xi d, xi c), xi (a, b, -xi b, xi a). */
static void finish(const sums *s, double f[4], double *jac)
{
    for (int i = 0; i < 4; i++)
        f[i] = s->f[i];
    if (jac == NULL)
        return;
    const double *m0 = s->d0, *m1 = s->d1, *m2 = s->d2;
    const double j[16] = {m0[0],  m0[1],  -m1[1], m1[0],  m0[2], m0[3], -m1[3], m1[2],
                          -m1[2], -m1[3], m2[3],  -m2[2], m1[0], m1[1], -m2[1], m2[0]};
    for (int i = 0; i < 16; i++)
        jac[i] = j[i];
}

/* Lower-order Gauss-Legendre rules (nodes >= 0 and weights; the rule is symmetric) for panels
 * far from every singular point, used only with the default 16-point rule. The n-point error
 * falls like M rho^(-2n) (M the integrand's size on the ellipse, large near the stator), so
 * the thresholds keep rho^(-2n) <= 3e-24: 4 points from rho 1000, 8 points from rho 30.
 * Measured against a 64-point rho_min 6 rule on 2e6 random states per law (|ur|/dR <= 0.95):
 * force and Jacobian agree to 4e-15 relative, as with 16 points everywhere (RHO_4 = 200 would
 * give 6e-14); tests/core/test_static.c checks a fixed set of states. Nodes and weights
 * computed in long double from P_n. */
#define RHO_4 1000.0
#define RHO_8 30.0
static const double gl4_x[2] = {0.33998104358485626, 0.86113631159405258};
static const double gl4_w[2] = {0.65214515486254614, 0.34785484513745386};
static const double gl8_x[4] = {0.1834346424956498, 0.52553240991632899, 0.79666647741362674,
                                0.96028985649753623};
static const double gl8_w[4] = {0.36268378337836198, 0.31370664587788729, 0.22238103445337447,
                                0.10122853629037626};

/* Real points xi where the integrand is singular (outside the rim when there is no contact). */
static int singular_points(const core_ump_nl *nl, const double u[4], double *pts)
{
    int n = 0;
    double d = nl->p.air_gap;
    if (nl->p.law == CORE_UMP_RADIAL) {
        /* |u0 + v xi|^2 = dR^2, u0 = (x, y), v = (ry, -rx) */
        double a = u[3] * u[3] + u[2] * u[2];
        double b = u[0] * u[3] - u[1] * u[2];
        double c = u[0] * u[0] + u[1] * u[1] - d * d;
        double disc = b * b - a * c;
        if (a > 0.0 && disc >= 0.0) {
            double q = -(b + copysign(sqrt(disc), b));
            if (q != 0.0) {
                pts[n++] = q / a;
                pts[n++] = c / q;
            } else {
                pts[n++] = 0.0;
            }
        }
    } else {
        if (u[3] != 0.0) {
            pts[n++] = (d - u[0]) / u[3];
            pts[n++] = (-d - u[0]) / u[3];
        }
        if (u[2] != 0.0) {
            pts[n++] = (u[1] - d) / u[2];
            pts[n++] = (u[1] + d) / u[2];
        }
    }
    return n;
}

/* Smallest Bernstein-ellipse parameter of the panel [a, b] over the singular points. */
static double panel_rho(double a, double b, const double *pts, int n_pts)
{
    double c = 0.5 * (a + b), L = 0.5 * (b - a), rho = INFINITY;
    for (int k = 0; k < n_pts; k++) {
        double t = fabs(pts[k] - c) / L;
        double r = t <= 1.0 ? 1.0 : t + sqrt((t - 1.0) * (t + 1.0));
        if (r < rho)
            rho = r;
    }
    return rho;
}

core_code core_ump_nl_force(const core_ump_nl *nl,
                            const double u[4],
                            double f[4],
                            double *jac,
                            core_ump_nl_info *info,
                            core_err *err)
{
    const core_ump_nl_params *p = &nl->p;
    core_ump_nl_info inf = {0};
    for (int i = 0; i < 4; i++)
        f[i] = 0.0;
    if (jac != NULL)
        for (int i = 0; i < 16; i++)
            jac[i] = 0.0;
    for (int i = 0; i < 4; i++) {
        if (!isfinite(u[i])) {
            if (info != NULL)
                *info = inf;
            return core_err_set(err, CORE_E_NONFINITE, "core_ump_nl_force",
                                "air-gap state u[%d] is not finite", i);
        }
    }
    double xa = p->offset - 0.5 * p->height, xb = p->offset + 0.5 * p->height;
    double sa = ratio_sq(nl, u, xa), sb = ratio_sq(nl, u, xb);
    inf.r_top = sqrt(sa);
    inf.r_bottom = sqrt(sb);
    inf.r_max = fmax(inf.r_top, inf.r_bottom);
    /* |ur|^2 is convex in xi, so the ends bound it; a point pull has one slice */
    if (!(sa < 1.0 && sb < 1.0) || !isfinite(inf.r_max)) {
        inf.contact = 1;
        if (info != NULL)
            *info = inf;
        return core_err_set(err, CORE_E_INVALID, "contact",
                            "the generator rim touches the stator (|ur|/dR = %.6g >= 1)",
                            inf.r_max);
    }
    double F[2], D[4];
    sums acc = {{0.0}, {0.0}, {0.0}, {0.0}};
    if (p->height == 0.0) {
        slice(p, u[0] + u[3] * p->offset, u[1] - u[2] * p->offset, F, D);
        accumulate(1.0, p->offset, F, D, &acc);
        finish(&acc, f, jac);
        if (info != NULL)
            *info = inf;
        return CORE_OK;
    }

    double pts[MAX_SINGULAR];
    int n_pts = singular_points(nl, u, pts);
    /* Panel edges, refined by bisecting the worst panel until all clear rho_min. */
    double edge[CORE_UMP_NL_PANELS_MAX + 1];
    int n_pan = 1;
    edge[0] = xa;
    edge[1] = xb;
    while (n_pts > 0) {
        int worst = -1;
        double worst_rho = p->rho_min;
        for (int k = 0; k < n_pan; k++) {
            double r = panel_rho(edge[k], edge[k + 1], pts, n_pts);
            if (r < worst_rho) {
                worst_rho = r;
                worst = k;
            }
        }
        if (worst < 0)
            break;
        if (n_pan >= p->max_panels) {
            inf.refined = 1;
            break;
        }
        for (int k = n_pan; k > worst; k--)
            edge[k + 1] = edge[k];
        edge[worst + 1] = 0.5 * (edge[worst] + edge[worst + 2]);
        n_pan++;
    }
    inf.panels = n_pan;
    int reduce = p->n_gauss == CORE_UMP_NL_GAUSS_DEFAULT;
    for (int k = 0; k < n_pan; k++) {
        double c = 0.5 * (edge[k] + edge[k + 1]), L = 0.5 * (edge[k + 1] - edge[k]);
        double rho = reduce ? panel_rho(edge[k], edge[k + 1], pts, n_pts) : 0.0;
        if (reduce && rho >= RHO_8) {
            const double *x = rho >= RHO_4 ? gl4_x : gl8_x, *w = rho >= RHO_4 ? gl4_w : gl8_w;
            int half = rho >= RHO_4 ? 2 : 4;
            for (int i = 0; i < half; i++) {
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    double xi = c + L * sgn * x[i];
                    slice(p, u[0] + u[3] * xi, u[1] - u[2] * xi, F, D);
                    accumulate(L * w[i] / p->height, xi, F, D, &acc);
                }
            }
            continue;
        }
        for (int i = 0; i < p->n_gauss; i++) {
            double xi = c + L * nl->gx[i];
            slice(p, u[0] + u[3] * xi, u[1] - u[2] * xi, F, D);
            accumulate(L * nl->gw[i] / p->height, xi, F, D, &acc);
        }
    }
    finish(&acc, f, jac);
    if (info != NULL)
        *info = inf;
    return CORE_OK;
}
