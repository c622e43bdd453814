/* core/ump_nl.c — nonlinear magnetic pull of the generator rim (MODEL §5; D 6-8). */
#include "core/ump_nl.h"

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
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < (n + 1) / 2; i++) {
        double z = cos(pi * (i + 0.75) / (n + 0.5));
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

/* Slice load F (N/m times h, i.e. per unit of xi/h) and its derivative D = dF/dur at ur. */
static void slice(const core_ump_nl_params *p, double u1, double u2, double F[2], double D[4])
{
    double d2 = p->air_gap * p->air_gap;
    if (p->law == CORE_UMP_RADIAL) {
        double om = 1.0 - (u1 * u1 + u2 * u2) / d2; /* > 0: contact is excluded earlier */
        double g = 1.0 / (om * sqrt(om));           /* (1 - s)^(-3/2) */
        double g5 = 3.0 * g / (om * d2);            /* 3 (1 - s)^(-5/2) / dR^2 */
        F[0] = p->ke * u1 * g;
        F[1] = p->ke * u2 * g;
        D[0] = p->ke * (g + g5 * u1 * u1); /* D(0,0) */
        D[1] = p->ke * g5 * u1 * u2;       /* D(1,0) */
        D[2] = D[1];                       /* D(0,1) */
        D[3] = p->ke * (g + g5 * u2 * u2); /* D(1,1) */
    } else {
        double o1 = 1.0 - u1 * u1 / d2, o2 = 1.0 - u2 * u2 / d2;
        double g1 = 1.0 / (o1 * sqrt(o1)), g2 = 1.0 / (o2 * sqrt(o2));
        F[0] = p->ke * u1 * g1;
        F[1] = p->ke * u2 * g2;
        D[0] = p->ke * (g1 + 3.0 * g1 * u1 * u1 / (o1 * d2));
        D[1] = 0.0;
        D[2] = 0.0;
        D[3] = p->ke * (g2 + 3.0 * g2 * u2 * u2 / (o2 * d2));
    }
    /* tangential (damper-winding) part, linear as in E: (kT)(ur2, -ur1) */
    F[0] += p->kt * u2;
    F[1] -= p->kt * u1;
    D[2] += p->kt;
    D[1] -= p->kt;
}

/* f += w B^T F, jac += w B^T D B with B = [[1, 0, 0, xi], [0, 1, -xi, 0]]. */
static void
accumulate(double w, double xi, const double F[2], const double D[4], double f[4], double *jac)
{
    f[0] += w * F[0];
    f[1] += w * F[1];
    f[2] -= w * xi * F[1];
    f[3] += w * xi * F[0];
    if (jac == NULL)
        return;
    const double b1[4] = {1.0, 0.0, 0.0, xi}, b2[4] = {0.0, 1.0, -xi, 0.0};
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 4; i++) {
            jac[i + 4 * j] +=
                w * (b1[i] * (D[0] * b1[j] + D[2] * b2[j]) + b2[i] * (D[1] * b1[j] + D[3] * b2[j]));
        }
    }
}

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
    if (p->height == 0.0) {
        slice(p, u[0] + u[3] * p->offset, u[1] - u[2] * p->offset, F, D);
        accumulate(1.0, p->offset, F, D, f, jac);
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
    for (int k = 0; k < n_pan; k++) {
        double c = 0.5 * (edge[k] + edge[k + 1]), L = 0.5 * (edge[k + 1] - edge[k]);
        for (int i = 0; i < p->n_gauss; i++) {
            double xi = c + L * nl->gx[i];
            slice(p, u[0] + u[3] * xi, u[1] - u[2] * xi, F, D);
            accumulate(L * nl->gw[i] / p->height, xi, F, D, f, jac);
        }
    }
    if (info != NULL)
        *info = inf;
    return CORE_OK;
}
