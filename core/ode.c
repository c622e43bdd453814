/* core/ode.c — Dormand-Prince 5(4) and 8(5,3) with PI control, dense output, events (see
 * core/ode.h). */
#include "core/ode.h"

#include <math.h>
#include <string.h>

#include "core/mem.h"

/* Dormand & Prince (1980) tableau, error weights (5th minus embedded 4th order) and Shampine's
 * (1986) dense-output coefficients, as tabulated by Hairer, Norsett & Wanner (dopri5). */
static const double C2 = 1.0 / 5.0, C3 = 3.0 / 10.0, C4 = 4.0 / 5.0, C5 = 8.0 / 9.0;
static const double A21 = 1.0 / 5.0;
static const double A31 = 3.0 / 40.0, A32 = 9.0 / 40.0;
static const double A41 = 44.0 / 45.0, A42 = -56.0 / 15.0, A43 = 32.0 / 9.0;
static const double A51 = 19372.0 / 6561.0, A52 = -25360.0 / 2187.0, A53 = 64448.0 / 6561.0,
                    A54 = -212.0 / 729.0;
static const double A61 = 9017.0 / 3168.0, A62 = -355.0 / 33.0, A63 = 46732.0 / 5247.0,
                    A64 = 49.0 / 176.0, A65 = -5103.0 / 18656.0;
static const double A71 = 35.0 / 384.0, A73 = 500.0 / 1113.0, A74 = 125.0 / 192.0,
                    A75 = -2187.0 / 6784.0, A76 = 11.0 / 84.0;
static const double E1 = 71.0 / 57600.0, E3 = -71.0 / 16695.0, E4 = 71.0 / 1920.0,
                    E5 = -17253.0 / 339200.0, E6 = 22.0 / 525.0, E7 = -1.0 / 40.0;
static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;

/* The same tableau as tables, for core_ode_coefficients only (attempt5 uses the constants). */
static const double DP5_C[7] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
static const double DP5_A[7 * 7] = {0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0, /* */
                                    1.0 / 5.0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    3.0 / 40.0,
                                    9.0 / 40.0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    44.0 / 45.0,
                                    -56.0 / 15.0,
                                    32.0 / 9.0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    19372.0 / 6561.0,
                                    -25360.0 / 2187.0,
                                    64448.0 / 6561.0,
                                    -212.0 / 729.0,
                                    0,
                                    0,
                                    0,
                                    9017.0 / 3168.0,
                                    -355.0 / 33.0,
                                    46732.0 / 5247.0,
                                    49.0 / 176.0,
                                    -5103.0 / 18656.0,
                                    0,
                                    0,
                                    35.0 / 384.0,
                                    0,
                                    500.0 / 1113.0,
                                    125.0 / 192.0,
                                    -2187.0 / 6784.0,
                                    11.0 / 84.0,
                                    0};
static const double DP5_E[7] = {
    71.0 / 57600.0, 0,          -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
    22.0 / 525.0,   -1.0 / 40.0};
static const double DP5_B[7] = {35.0 / 384.0, 0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0,
                                11.0 / 84.0,  0};

/* DOP853 (Prince & Dormand 1981) as in Hairer's dop853.f (Solving ODEs I, 2nd ed., §II.5,
 * dense output §II.6), digits as printed there (also scipy/integrate/_ivp/
 * dop853_coefficients.py). Stages 0..11 are the method (stage 11 at c = 1), stage 12 is
 * f(t + h, y1) (FSAL; its row of A is B), stages 13..15 belong to the dense output only.
 * Row-major A853[i][j], j < i. The order conditions and the 8th order are checked in
 * tests/core/test_ode.c. */
enum { S853 = 12, S853_EXT = 16 };
static const double C853[S853_EXT] = {0.0,
                                      0.526001519587677318785587544488e-01,
                                      0.789002279381515978178381316732e-01,
                                      0.118350341907227396726757197510,
                                      0.281649658092772603273242802490,
                                      0.333333333333333333333333333333,
                                      0.25,
                                      0.307692307692307692307692307692,
                                      0.651282051282051282051282051282,
                                      0.6,
                                      0.857142857142857142857142857142,
                                      1.0,
                                      1.0,
                                      0.1,
                                      0.2,
                                      0.777777777777777777777777777778};
static const double A853[S853_EXT][S853_EXT] = {
    {0},
    {5.26001519587677318785587544488e-2},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
    {2.95875854768068491816892993775e-2, 0, 8.87627564304205475450678981324e-2},
    {2.41365134159266685502369798665e-1, 0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1},
    {3.7037037037037037037037037037e-2, 0, 0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1},
    {3.7109375e-2, 0, 0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2,
     -1.7578125e-2},
    {3.70920001185047927108779319836e-2, 0, 0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
     8.27378916381402288758473766002e-3},
    {6.24110958716075717114429577812e-1, 0, 0, -3.36089262944694129406857109825,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
     2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
    {4.77662536438264365890433908527e-1, 0, 0, -2.48811461997166764192642586468,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
     1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2},
    {-9.3714243008598732571704021658e-1, 0, 0, 5.18637242884406370830023853209,
     1.09143734899672957818500254654, -8.14978701074692612513997267357,
     -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762, -3.0467644718982195003823669022},
    {2.27331014751653820792359768449, 0, 0, -1.05344954667372501984066689879e1,
     -2.00087205822486249909675718444, -1.79589318631187989172765950534e1,
     2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
     -8.87285693353062954433549289258, 1.23605671757943030647266201528e1,
     6.43392746015763530355970484046e-1},
    {5.42937341165687622380535766363e-2, 0, 0, 0, 0, 4.45031289275240888144113950566,
     1.89151789931450038304281599044, -5.8012039600105847814672114227,
     3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
     2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2},
    {5.61675022830479523392909219681e-2, 0, 0, 0, 0, 0, 2.53500210216624811088794765333e-1,
     -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1,
     1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3,
     7.56789766054569976138603589584e-3, -8.298e-3},
    {3.18346481635021405060768473261e-2, 0, 0, 0, 0, 2.83009096723667755288322961402e-2,
     5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0, 0,
     -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4,
     -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1},
    {-4.28896301583791923408573538692e-1, 0, 0, 0, 0, -4.69762141536116384314449447206,
     7.68342119606259904184240953878, 4.06898981839711007970213554331,
     3.56727187455281109270669543021e-1, 0, 0, 0, -1.39902416515901462129418009734e-3,
     2.9475147891527723389556272149, -9.15095847217987001081870187138}};
/* Weights of the 8th-order solution (= row 12 of A), padded to 16 stages. */
static const double B853[S853_EXT] = {5.42937341165687622380535766363e-2,
                                      0,
                                      0,
                                      0,
                                      0,
                                      4.45031289275240888144113950566,
                                      1.89151789931450038304281599044,
                                      -5.8012039600105847814672114227,
                                      3.1116436695781989440891606237e-1,
                                      -1.52160949662516078556178806805e-1,
                                      2.01365400804030348374776537501e-1,
                                      4.47106157277725905176885569043e-2,
                                      0,
                                      0,
                                      0,
                                      0};
/* The 3rd-order weights bhh of dop853.f (nonzero at stages 0, 8, 11), and b minus them. */
static const double BHH0 = 0.244094488188976377952755905512,
                    BHH8 = 0.733846688281611857341361741547,
                    BHH11 = 0.220588235294117647058823529412e-1;
static const double E3_853[S853_EXT] = {
    5.42937341165687622380535766363e-2 - 0.244094488188976377952755905512,
    0,
    0,
    0,
    0,
    4.45031289275240888144113950566,
    1.89151789931450038304281599044,
    -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1 - 0.733846688281611857341361741547,
    -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2 - 0.220588235294117647058823529412e-1};
/* 8th-order weights minus the embedded 5th-order ones (er of dop853.f). */
static const double ER853[S853_EXT] = {0.1312004499419488073250102996e-1,
                                       0,
                                       0,
                                       0,
                                       0,
                                       -0.1225156446376204440720569753e1,
                                       -0.4957589496572501915214079952,
                                       0.1664377182454986536961530415e1,
                                       -0.3503288487499736816886487290,
                                       0.3341791187130174790297318841,
                                       0.8192320648511571246570742613e-1,
                                       -0.2235530786388629525884427845e-1};
/* Dense output: the terms 4..7 of the continuous extension (d4.. d7 of dop853.f) over the 16
 * stages (column 12 is f(t + h, y1)). */
static const double D853[4][S853_EXT] = {
    {-0.84289382761090128651353491142e1, 0, 0, 0, 0, 0.56671495351937776962531783590,
     -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1,
     0.21170345824450282767155149946e1, -0.87139158377797299206789907490,
     0.22404374302607882758541771650e1, 0.63157877876946881815570249290,
     -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2,
     -0.91946323924783554000451984436e1, -0.44360363875948939664310572000e1},
    {0.10427508642579134603413151009e2, 0, 0, 0, 0, 0.24228349177525818288430175319e3,
     0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3,
     -0.22113666853125306036270938578e2, 0.77334326684722638389603898808e1,
     -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1,
     0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2,
     -0.93529243588444783865713862664e1, 0.35816841486394083752465898540e2},
    {0.19985053242002433820987653617e2, 0, 0, 0, 0, -0.38703730874935176555105901742e3,
     -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3,
     -0.11573902539959630126141871134e2, 0.68812326946963000169666922661e1,
     -0.10006050966910838403183860980e1, 0.77771377980534432092869265740,
     -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2,
     0.84320405506677161018159903784e2, 0.11992291136182789328035130030e2},
    {-0.25693933462703749003312586129e2, 0, 0, 0, 0, -0.15418974869023643374053993627e3,
     -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3,
     0.93405324183624310003907691704e2, -0.37458323136451633156875139351e2,
     0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2,
     -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2,
     -0.39177261675615439165231486172e2, -0.14972683625798562581422125276e3}};

/* Vectors of n: y, f, ynew, fnew, ytmp, err3, atol, 15 stage buffers k[1..15], 8 dense
 * coefficient vectors d[0..7]. */
enum { NVEC = 7 + 15 + 8 };

/* Nonzeros of one linear combination of stages (a row of A, b, error or dense weights). */
typedef struct lc_row {
    int nnz;
    unsigned char idx[S853_EXT];
    double val[S853_EXT];
} lc_row;
/* rows[1..15]: rows of A853; then b, the 5th-order error weights, d4..d7. */
enum { ROW_B = S853_EXT, ROW_E5, ROW_D, N_ROWS = ROW_D + 4 };

struct core_ode {
    size_t n, n_ev;
    lc_row rows[N_ROWS]; /* DOP853's tableau, nonzeros only (built by create) */
    double *blk;         /* the one allocation holding every vector */
    double *y, *f;       /* state at t and f(t, y) (= stage 0 of the next step) */
    double *k[S853_EXT]; /* stages 1..15 (k[0] unused: stage 0 is f); DOPRI5 uses 1..5 */
    double *ynew, *fnew; /* candidate end state and f there (FSAL) */
    double *ytmp;        /* stage argument / interpolation scratch */
    double *e3;          /* DOP853: 3rd-order error vector */
    /* Dense output of the last step: y(t0 + th h) = d0 + th (d1 + (1 - th) (d2 + th (d3 +
     * (1 - th) (d4 + ...)))) with n_dense terms after d0 (DOPRI5: 4; DOP853: 3 = cubic
     * Hermite until prepared, then 7). */
    double *d[8];
    double *atol;         /* per-component absolute tolerance */
    double *g0, *g1, *gs; /* events at step start, at a sample, scratch */
    double t, t_prev, h, facold, h_last;
    int n_dense, can_prepare; /* terms of the dense output; DOP853 stages of the last step kept */
    int reject_last, ready;
    core_ode_rhs_fn rhs;
    core_ode_event_fn ev;
    void *ctx;
    core_ode_params p;
    core_ode_stats st;
};

void core_ode_params_default(core_ode_params *p)
{
    memset(p, 0, sizeof *p);
    p->rtol = 1e-8;
    p->atol = 1e-10;
    p->atol_v = NULL;
    p->h_init = 0.0;
    p->h_max = 0.0;
    p->h_min = 0.0;
    p->safety = 0.9;
    p->fac_min = 0.2;
    p->fac_max = 10.0;
    p->beta = 0.04;
    p->max_reject = 50;
    p->event_samples = 3;
    p->event_tol = 1e-12;
    p->method = CORE_ODE_DOPRI5;
}

static void compress_row(const double *a, size_t s, lc_row *r)
{
    r->nnz = 0;
    for (size_t j = 0; j < s; j++)
        if (a[j] != 0.0) {
            r->idx[r->nnz] = (unsigned char)j;
            r->val[r->nnz] = a[j];
            r->nnz++;
        }
}

core_code core_ode_create(size_t n, size_t n_events, core_ode **out, core_err *err)
{
    *out = NULL;
    if (n == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "an ODE system needs at least one equation");
    if (n > ((size_t)-1) / (64 * sizeof(double)) || n_events > ((size_t)-1) / (8 * sizeof(double)))
        return core_err_set(err, CORE_E_LIMIT, __func__, "ODE system too large");
    core_ode *o = core_calloc(1, sizeof *o);
    if (!o)
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the integrator");
    o->n = n;
    o->n_ev = n_events;
    size_t len = NVEC * n + 3 * n_events;
    double *blk = core_malloc(len * sizeof(double));
    if (!blk) {
        core_free(o);
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the integrator");
    }
    memset(blk, 0, len * sizeof(double));
    double *b = blk;
    double **v[] = {&o->y, &o->f, &o->ynew, &o->fnew, &o->ytmp, &o->e3, &o->atol};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++, b += n)
        *v[i] = b;
    o->k[0] = NULL;
    for (size_t i = 1; i < S853_EXT; i++, b += n)
        o->k[i] = b;
    for (size_t i = 0; i < 8; i++, b += n)
        o->d[i] = b;
    o->blk = blk;
    o->g0 = blk + NVEC * n;
    o->g1 = o->g0 + n_events;
    o->gs = o->g1 + n_events;
    for (size_t r = 1; r < S853_EXT; r++)
        compress_row(A853[r], r, &o->rows[r]);
    compress_row(B853, S853, &o->rows[ROW_B]);
    compress_row(ER853, S853, &o->rows[ROW_E5]);
    for (size_t r = 0; r < 4; r++)
        compress_row(D853[r], S853_EXT, &o->rows[ROW_D + r]);
    core_ode_params_default(&o->p);
    *out = o;
    return CORE_OK;
}

void core_ode_destroy(core_ode *ode)
{
    if (!ode)
        return;
    core_free(ode->blk);
    core_free(ode);
}

static double scaled_norm(const core_ode *o, const double *v, const double *ya, const double *yb)
{
    double s = 0.0;
    for (size_t i = 0; i < o->n; i++) {
        double m = fabs(ya[i]);
        if (yb && fabs(yb[i]) > m)
            m = fabs(yb[i]);
        double sc = o->atol[i] + o->p.rtol * m;
        double e = v[i] / sc;
        s += e * e;
    }
    return sqrt(s / (double)o->n);
}

static core_code call_rhs(core_ode *o, double t, const double *y, double *f, core_err *err)
{
    o->st.n_rhs++;
    return o->rhs(o->ctx, t, y, f, err);
}

/* Order of the propagated solution (the initial step's exponent is 1 / order). */
static double method_order(const core_ode *o)
{
    return o->p.method == CORE_ODE_DOP853 ? 8.0 : 5.0;
}

/* Hairer's initial step: h0 from |y0| / |f0|, then the second-derivative estimate. */
static core_code initial_step(core_ode *o, core_err *err)
{
    size_t n = o->n;
    double d0 = scaled_norm(o, o->y, o->y, NULL), d1 = scaled_norm(o, o->f, o->y, NULL);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    if (o->p.h_max > 0 && h0 > o->p.h_max)
        h0 = o->p.h_max;
    for (size_t i = 0; i < n; i++)
        o->ytmp[i] = o->y[i] + h0 * o->f[i];
    core_code rc = call_rhs(o, o->t + h0, o->ytmp, o->k[2], err);
    if (rc != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        o->k[3][i] = (o->k[2][i] - o->f[i]) / h0;
    double d2 = scaled_norm(o, o->k[3], o->y, NULL);
    double dm = d1 > d2 ? d1 : d2;
    double h1 = dm <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / dm, 1.0 / method_order(o));
    double h = fmin(100.0 * h0, h1);
    if (o->p.h_max > 0 && h > o->p.h_max)
        h = o->p.h_max;
    o->h = h;
    return CORE_OK;
}

core_code core_ode_init(core_ode *ode,
                        double t0,
                        const double *y0,
                        core_ode_rhs_fn rhs,
                        core_ode_event_fn ev,
                        void *ctx,
                        const core_ode_params *par,
                        core_err *err)
{
    core_ode *o = ode;
    o->ready = 0;
    o->can_prepare = 0;
    if (par)
        o->p = *par;
    else
        core_ode_params_default(&o->p);
    const core_ode_params *p = &o->p;
    if (!rhs || !(p->rtol >= 0.0) || !isfinite(p->rtol) || !(p->safety > 0.0 && p->safety <= 1.0) ||
        !(p->fac_min > 0.0 && p->fac_min < 1.0) || !(p->fac_max > 1.0) ||
        !(p->beta >= 0.0 && p->beta < 0.2) || p->max_reject < 1 || p->event_samples < 0 ||
        !(p->event_tol > 0.0) || !(p->h_max >= 0.0) || !(p->h_min >= 0.0) || !(p->h_init >= 0.0) ||
        !isfinite(t0) || (p->method != CORE_ODE_DOPRI5 && p->method != CORE_ODE_DOP853))
        return core_err_set(err, CORE_E_INVALID, __func__, "invalid integrator parameters");
    for (size_t i = 0; i < o->n; i++) {
        double a = p->atol_v ? p->atol_v[i] : p->atol;
        if (!(a >= 0.0) || !isfinite(a) || (a == 0.0 && p->rtol == 0.0))
            return core_err_set(
                err, CORE_E_INVALID, __func__,
                "absolute tolerance %zu must be >= 0 and finite (> 0 when rtol = 0)", i);
        o->atol[i] = a;
        if (!isfinite(y0[i]))
            return core_err_set(err, CORE_E_NONFINITE, __func__, "initial state %zu is not finite",
                                i);
    }
    o->p.atol_v = NULL; /* copied into o->atol; the caller's array is not kept */
    memcpy(o->y, y0, o->n * sizeof(double));
    o->t = o->t_prev = t0;
    o->h_last = 0.0;
    o->rhs = rhs;
    o->ev = o->n_ev ? ev : NULL;
    o->ctx = ctx;
    o->facold = 1e-4;
    o->reject_last = 0;
    memset(&o->st, 0, sizeof o->st);
    core_code rc = call_rhs(o, t0, o->y, o->f, err);
    if (rc != CORE_OK)
        return rc;
    if (p->h_init > 0.0) {
        o->h = p->h_init;
        if (p->h_max > 0 && o->h > p->h_max)
            o->h = p->h_max;
    } else {
        rc = initial_step(o, err);
        if (rc != CORE_OK)
            return rc;
    }
    /* Dense output before the first step: constant y0 (the other terms 0). */
    memcpy(o->d[0], o->y, o->n * sizeof(double));
    for (int j = 1; j < 8; j++)
        memset(o->d[j], 0, o->n * sizeof(double));
    o->n_dense = p->method == CORE_ODE_DOP853 ? 3 : 4;
    if (o->ev)
        o->ev(o->ctx, t0, o->y, o->g0);
    o->ready = 1;
    return CORE_OK;
}

/* One Dormand-Prince 5(4) attempt of size h from (t, y, f): ynew, fnew, and the scaled error. */
static core_code attempt5(core_ode *o, double h, double *errn, core_err *err)
{
    size_t n = o->n;
    const double *y = o->y, *k1 = o->f;
    double *yt = o->ytmp, t = o->t;
    double *k2 = o->k[1], *k3 = o->k[2], *k4 = o->k[3], *k5 = o->k[4], *k6 = o->k[5];
    core_code rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * A21 * k1[i];
    if ((rc = call_rhs(o, t + C2 * h, yt, k2, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    if ((rc = call_rhs(o, t + C3 * h, yt, k3, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    if ((rc = call_rhs(o, t + C4 * h, yt, k4, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    if ((rc = call_rhs(o, t + C5 * h, yt, k5, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    if ((rc = call_rhs(o, t + h, yt, k6, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        o->ynew[i] =
            y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    if ((rc = call_rhs(o, t + h, o->ynew, o->fnew, err)) != CORE_OK)
        return rc;
    /* Error vector into k2 (no longer needed: the dense output does not use it). */
    for (size_t i = 0; i < n; i++)
        k2[i] =
            h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * o->fnew[i]);
    *errn = scaled_norm(o, k2, y, o->ynew);
    return CORE_OK;
}

/* out = base + scale sum_m r->val[m] K[r->idx[m]] (base NULL: 0): the tableau's nonzeros only.
 * Blocks of 8 (then 4, then 1) components are summed in registers over all stages
 * (independent chains the compiler pairs into vector operations; a plain axpy per stage
 * would load and store out once per stage). */
static void combine(size_t n,
                    const double *base,
                    double scale,
                    const lc_row *r,
                    const double *const *K,
                    double *out)
{
    size_t i = 0;
    int nnz = r->nnz;
    for (; i + 8 <= n; i += 8) {
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, s5 = 0.0, s6 = 0.0, s7 = 0.0;
        for (int m = 0; m < nnz; m++) {
            double aj = r->val[m];
            const double *kj = K[r->idx[m]] + i;
            s0 += aj * kj[0];
            s1 += aj * kj[1];
            s2 += aj * kj[2];
            s3 += aj * kj[3];
            s4 += aj * kj[4];
            s5 += aj * kj[5];
            s6 += aj * kj[6];
            s7 += aj * kj[7];
        }
        double b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        if (base)
            memcpy(b, base + i, sizeof b);
        out[i] = b[0] + scale * s0;
        out[i + 1] = b[1] + scale * s1;
        out[i + 2] = b[2] + scale * s2;
        out[i + 3] = b[3] + scale * s3;
        out[i + 4] = b[4] + scale * s4;
        out[i + 5] = b[5] + scale * s5;
        out[i + 6] = b[6] + scale * s6;
        out[i + 7] = b[7] + scale * s7;
    }
    for (; i + 4 <= n; i += 4) {
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        for (int m = 0; m < nnz; m++) {
            double aj = r->val[m];
            const double *kj = K[r->idx[m]] + i;
            s0 += aj * kj[0];
            s1 += aj * kj[1];
            s2 += aj * kj[2];
            s3 += aj * kj[3];
        }
        double b[4] = {0, 0, 0, 0};
        if (base)
            memcpy(b, base + i, sizeof b);
        out[i] = b[0] + scale * s0;
        out[i + 1] = b[1] + scale * s1;
        out[i + 2] = b[2] + scale * s2;
        out[i + 3] = b[3] + scale * s3;
    }
    for (; i < n; i++) {
        double s0 = 0.0;
        for (int m = 0; m < nnz; m++)
            s0 += r->val[m] * K[r->idx[m]][i];
        out[i] = (base ? base[i] : 0.0) + scale * s0;
    }
}

/* One DOP853 attempt of size h from (t, y, f): stages 1..11, ynew, fnew (stage 12), and the
 * error norm of dop853.f combining the 5th- and 3rd-order estimates. */
static core_code attempt853(core_ode *o, double h, double *errn, core_err *err)
{
    size_t n = o->n;
    const double *y = o->y;
    const double *K[S853 + 1];
    K[0] = o->f;
    for (size_t s = 1; s < S853; s++)
        K[s] = o->k[s];
    K[S853] = o->fnew;
    core_code rc;
    for (size_t s = 1; s < S853; s++) {
        combine(n, y, h, &o->rows[s], K, o->ytmp);
        if ((rc = call_rhs(o, o->t + C853[s] * h, o->ytmp, o->k[s], err)) != CORE_OK)
            return rc;
    }
    /* sum b k into e3 first: ynew from it, and e3 = sum (b - bhh) k with bhh's 3 nonzeros
     * (dop853.f's way; E3_853 is the same weights, kept for core_ode_coefficients) */
    double *e3 = o->e3;
    combine(n, NULL, 1.0, &o->rows[ROW_B], K, e3);
    for (size_t i = 0; i < n; i++)
        o->ynew[i] = y[i] + h * e3[i];
    if ((rc = call_rhs(o, o->t + h, o->ynew, o->fnew, err)) != CORE_OK)
        return rc;
    /* e5 = sum (b - b5) k into ytmp, e3 = sum (b - b3) k into e3 (dop853.f's er, bhh). */
    double *e5 = o->ytmp;
    combine(n, NULL, 1.0, &o->rows[ROW_E5], K, e5);
    for (size_t i = 0; i < n; i++)
        e3[i] -= BHH0 * K[0][i] + BHH8 * K[8][i] + BHH11 * K[11][i];
    double n5 = 0.0, n3 = 0.0;
    for (size_t i = 0; i < n; i++) {
        double m = fmax(fabs(y[i]), fabs(o->ynew[i]));
        double sc = o->atol[i] + o->p.rtol * m;
        double a = e5[i] / sc, b = e3[i] / sc;
        n5 += a * a;
        n3 += b * b;
    }
    double deno = n5 + 0.01 * n3;
    if (deno <= 0.0)
        deno = 1.0;
    *errn = fabs(h) * n5 / sqrt((double)n * deno);
    return CORE_OK;
}

static core_code attempt(core_ode *o, double h, double *errn, core_err *err)
{
    return o->p.method == CORE_ODE_DOP853 ? attempt853(o, h, errn, err) : attempt5(o, h, errn, err);
}

/* Dense output of the step [t, t + h] just attempted (uses y, f, the stages, ynew, fnew):
 * Shampine's extension for DOPRI5; for DOP853 the cubic Hermite terms only (the 7th-order
 * terms come from dense_full853). */
static void dense_prepare(core_ode *o, double h)
{
    const double *k3 = o->k[2], *k4 = o->k[3], *k5 = o->k[4], *k6 = o->k[5];
    if (o->p.method == CORE_ODE_DOP853) {
        for (size_t i = 0; i < o->n; i++) {
            double dy = o->ynew[i] - o->y[i], bspl = h * o->f[i] - dy;
            o->d[0][i] = o->y[i];
            o->d[1][i] = dy;
            o->d[2][i] = bspl;
            o->d[3][i] = dy - h * o->fnew[i] - bspl;
        }
        o->n_dense = 3;
        return;
    }
    for (size_t i = 0; i < o->n; i++) {
        double dy = o->ynew[i] - o->y[i], bspl = h * o->f[i] - dy;
        o->d[0][i] = o->y[i];
        o->d[1][i] = dy;
        o->d[2][i] = bspl;
        o->d[3][i] = dy - h * o->fnew[i] - bspl;
        o->d[4][i] = h * (D1 * o->f[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] +
                          D7 * o->fnew[i]);
    }
    o->n_dense = 4;
}

/* DOP853's 3 extra stages and the 7th-order terms d4..d7 of the step [t0, t0 + h] from y0
 * (= d[0]), stage 0 (f0), stages 1..11 and stage 12 (f1), with the Hermite terms d1..d3
 * already prepared. */
static core_code
dense_full853(core_ode *o, double t0, double h, const double *f0, const double *f1, core_err *err)
{
    size_t n = o->n;
    const double *K[S853_EXT];
    K[0] = f0;
    for (size_t s = 1; s < S853; s++)
        K[s] = o->k[s];
    K[S853] = f1;
    for (size_t s = S853 + 1; s < S853_EXT; s++)
        K[s] = o->k[s];
    core_code rc;
    for (size_t s = S853 + 1; s < S853_EXT; s++) {
        combine(n, o->d[0], h, &o->rows[s], K, o->ytmp);
        if ((rc = call_rhs(o, t0 + C853[s] * h, o->ytmp, o->k[s], err)) != CORE_OK)
            return rc;
    }
    for (size_t r = 0; r < 4; r++)
        combine(n, NULL, h, &o->rows[ROW_D + r], K, o->d[4 + r]);
    o->n_dense = 7;
    return CORE_OK;
}

core_code core_ode_dense_prepare(core_ode *ode, core_err *err)
{
    core_ode *o = ode;
    if (o->p.method != CORE_ODE_DOP853 || o->n_dense == 7 || (o->ready && o->st.steps == 0))
        return CORE_OK;
    if (!o->ready || !o->can_prepare)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "the dense output can be completed only right after a step");
    /* After commit the start's f is in fnew and the end's f in f (swapped). */
    return dense_full853(o, o->t_prev, o->h_last, o->fnew, o->f, err);
}

static double dense_one(const core_ode *o, size_t i, double th)
{
    double th1 = 1.0 - th, acc = o->d[o->n_dense][i];
    for (int j = o->n_dense - 1; j >= 1; j--)
        acc = o->d[j][i] + ((j & 1) ? th1 : th) * acc;
    return o->d[0][i] + th * acc;
}

/* All n components at th: dense_one's recurrence for blocks of 4 components held in
 * registers (the same operations in the same order as dense_one). */
static void dense_vec(const core_ode *o, double th, double *y)
{
    size_t n = o->n, i = 0;
    int m = o->n_dense;
    double th1 = 1.0 - th;
    for (; i + 4 <= n; i += 4) {
        const double *dm = o->d[m] + i;
        double a0 = dm[0], a1 = dm[1], a2 = dm[2], a3 = dm[3];
        for (int j = m - 1; j >= 1; j--) {
            const double *dj = o->d[j] + i;
            double w = (j & 1) ? th1 : th;
            a0 = dj[0] + w * a0;
            a1 = dj[1] + w * a1;
            a2 = dj[2] + w * a2;
            a3 = dj[3] + w * a3;
        }
        const double *d0 = o->d[0] + i;
        y[i] = d0[0] + th * a0;
        y[i + 1] = d0[1] + th * a1;
        y[i + 2] = d0[2] + th * a2;
        y[i + 3] = d0[3] + th * a3;
    }
    for (; i < n; i++)
        y[i] = dense_one(o, i, th);
}

/* Dense output on the step [t0, t0 + h] being examined (coefficients prepared). */
static void dense_all(const core_ode *o, double t0, double h, double t, double *y)
{
    dense_vec(o, h > 0 ? (t - t0) / h : 0.0, y);
}

void core_ode_dense(const core_ode *ode, double t, size_t n_comp, const size_t *comp, double *y)
{
    double h = ode->t - ode->t_prev;
    double th = h > 0 ? (t - ode->t_prev) / h : 0.0;
    if (th < 0.0)
        th = 0.0;
    if (th > 1.0)
        th = 1.0;
    if (n_comp > ode->n)
        n_comp = ode->n;
    if (!comp && n_comp == ode->n) {
        dense_vec(ode, th, y);
        return;
    }
    for (size_t j = 0; j < n_comp; j++)
        y[j] = dense_one(ode, comp ? comp[j] : j, th);
}

static int crosses(double a, double b)
{
    return (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0);
}

/* Illinois root of event k on [ta, tb] (crosses(ga, gb)) on the prepared dense output. */
static double
locate(core_ode *o, size_t k, double t0, double h, double ta, double ga, double tb, double gb)
{
    double tol = o->p.event_tol;
    int side = 0;
    for (int it = 0; it < 200 && fabs(tb - ta) > tol; it++) {
        double tc = (ta * gb - tb * ga) / (gb - ga);
        if (!(tc > fmin(ta, tb) && tc < fmax(ta, tb)))
            tc = 0.5 * (ta + tb);
        dense_all(o, t0, h, tc, o->ytmp);
        o->ev(o->ctx, tc, o->ytmp, o->gs);
        double gc = o->gs[k];
        if (gc == 0.0)
            return tc;
        if (crosses(ga, gc)) {
            tb = tc;
            gb = gc;
            if (side == -1)
                ga *= 0.5;
            side = -1;
        } else {
            ta = tc;
            ga = gc;
            if (side == 1)
                gb *= 0.5;
            side = 1;
        }
    }
    return tb; /* on the far side of the root: the event has happened at the cut */
}

/* Earliest event root in (t0 + tmin, t0 + h] of the prepared step; *k = -1 when none.
 * tmin (>= event_tol) is the minimum cut: a root closer than that to t0 is the crossing that
 * ended the previous step (its end state may sit on either side of g = 0 by round-off or by
 * the RK step's own error) and is ignored, so the same crossing never cuts a second,
 * near-empty step. *seen (may be NULL) = 1 when any sign change was seen (also one ignored). */
static double find_event(core_ode *o, double t0, double h, double tmin, int *kout, int *seen)
{
    *kout = -1;
    if (seen)
        *seen = 0;
    double best = t0 + h;
    int ns = o->p.event_samples;
    for (size_t k = 0; k < o->n_ev; k++) {
        double ta = t0, ga = o->g0[k];
        for (int j = 1; j <= ns + 1; j++) {
            double tb = j == ns + 1 ? t0 + h : t0 + h * (double)j / (double)(ns + 1);
            if (tb > best)
                break;
            if (j == ns + 1) {
                o->ev(o->ctx, tb, o->ynew, o->gs);
            } else {
                dense_all(o, t0, h, tb, o->ytmp);
                o->ev(o->ctx, tb, o->ytmp, o->gs);
            }
            double gb = o->gs[k];
            if (crosses(ga, gb)) {
                if (seen)
                    *seen = 1;
                double r = locate(o, k, t0, h, ta, ga, tb, gb);
                if (r - t0 > tmin) {
                    if (r < best || *kout < 0) {
                        best = r;
                        *kout = (int)k;
                    }
                    break;
                }
            }
            ta = tb;
            ga = gb;
        }
    }
    return best;
}

/* Events of the accepted attempt [t, t + h] (dense output prepared by dense_prepare). DOP853
 * first scans on its cubic Hermite terms; when any sign change is seen it evaluates the 3
 * extra stages and scans and locates again on the 7th-order dense output. */
static core_code step_events(core_ode *o, double h, double tmin, double *tr, int *k, core_err *err)
{
    int seen = 0;
    *tr = find_event(o, o->t, h, tmin, k, &seen);
    if (seen && o->p.method == CORE_ODE_DOP853) {
        core_code rc = dense_full853(o, o->t, h, o->f, o->fnew, err);
        if (rc != CORE_OK)
            return rc;
        *tr = find_event(o, o->t, h, tmin, k, NULL);
    }
    return CORE_OK;
}

static void commit(core_ode *o, double h)
{
    double *s;
    o->t_prev = o->t;
    o->t = o->t + h;
    o->h_last = h;
    s = o->y;
    o->y = o->ynew;
    o->ynew = s;
    s = o->f;
    o->f = o->fnew;
    o->fnew = s;
}

core_code core_ode_step(core_ode *ode, double t_stop, int *event, core_err *err)
{
    core_ode *o = ode;
    if (event)
        *event = -1;
    if (!o->ready)
        return core_err_set(err, CORE_E_INVALID, __func__, "integrator used before init");
    if (!(t_stop > o->t))
        return core_err_set(err, CORE_E_INVALID, __func__, "t_stop %.17g is not after t %.17g",
                            t_stop, o->t);
    const core_ode_params *p = &o->p;
    /* The attempts below overwrite the stages of the last step. */
    o->can_prepare = 0;
    double expo1 = p->method == CORE_ODE_DOP853 ? 0.125 - p->beta * 0.2 : 0.2 - p->beta * 0.75;
    double hmin = p->h_min > 0 ? p->h_min : 1e-14 * fabs(o->t) + 1e-300;
    /* Minimum cut at an event: the root tolerance, but never below hmin, so that a cut step
     * always moves t by many ulps even late in a long run. */
    double tmin = fmax(p->event_tol, hmin);
    int root_retried = 0; /* a rejected attempt has already been retried up to its root */
    for (int tries = 0;; tries++) {
        double h = o->h;
        if (p->h_max > 0 && h > p->h_max)
            h = p->h_max;
        int last = 0;
        if (o->t + h >= t_stop || o->t + 1.01 * h >= t_stop) {
            h = t_stop - o->t;
            last = 1;
        }
        if (h < hmin)
            return core_err_set(err, CORE_E_NOCONV, __func__,
                                "step size %.3g underflow at t = %.17g", h, o->t);
        double en;
        core_code rc = attempt(o, h, &en, err);
        if (rc != CORE_OK)
            return rc;
        if (!isfinite(en)) {
            o->st.rejected++;
            o->h = h * p->fac_min;
            o->reject_last = 1;
            if (tries + 1 >= p->max_reject)
                return core_err_set(err, CORE_E_NONFINITE, __func__,
                                    "the solution is not finite near t = %.17g", o->t);
            continue;
        }
        double fac11 = pow(en, expo1);
        if (en <= 1.0) {
            double fac = p->beta > 0.0 ? fac11 / pow(o->facold, p->beta) : fac11;
            fac = fmax(1.0 / p->fac_max, fmin(1.0 / p->fac_min, fac / p->safety));
            double hnew = h / fac;
            if (o->reject_last && hnew > h)
                hnew = h;
            o->facold = fmax(en, 1e-4);
            o->reject_last = 0;
            if (last && h < o->h && hnew < o->h)
                hnew = o->h; /* a step shortened to t_stop says little about the next one */
            if (p->h_max > 0 && hnew > p->h_max)
                hnew = p->h_max;
            dense_prepare(o, h);
            int k = -1;
            if (o->ev) {
                double tr;
                rc = step_events(o, h, tmin, &tr, &k, err);
                if (rc != CORE_OK)
                    return rc;
                if (k >= 0 && tr < o->t + h) {
                    /* Cut the step at the root: recompute a true RK step to it. */
                    double hc = tr - o->t, en2;
                    rc = attempt(o, hc, &en2, err);
                    if (rc != CORE_OK)
                        return rc;
                    dense_prepare(o, hc);
                    h = hc;
                    last = 0;
                    o->st.events++;
                } else if (k >= 0) {
                    o->st.events++;
                }
            }
            commit(o, h);
            if (last)
                o->t = t_stop; /* land exactly */
            o->h = hnew;
            o->st.steps++;
            o->can_prepare = 1;
            if (o->ev)
                o->ev(o->ctx, o->t, o->y, o->g0);
            if (event)
                *event = k;
            return CORE_OK;
        }
        o->st.rejected++;
        double hctl = h / fmin(1.0 / p->fac_min, fac11 / p->safety); /* < h: en > 1 */
        o->h = hctl;
        o->reject_last = 1;
        if (o->ev) {
            /* A rejected step that crosses an event was most likely rejected because of the
             * kink there: retry up to the root (located on this attempt's dense output; DOP853:
             * its cubic Hermite terms, a step-size guess only), where the solution is smooth,
             * instead of shrinking blindly across it. Two rules keep this from looping (a stiff
             * contact, kC = 1e11 N/m, chattering at r = delta used to end in "50 rejected steps
             * in a row", tests/core/test_ode.c):
             * - the root must lie inside the attempt by more than the minimum cut tmin. An
             *   attempt that already ends on the root (it was the retry; its end sits just
             *   past g = 0, as locate leaves it) finds that same root again, and "retrying"
             *   it would repeat the identical rejected attempt forever. Its error is not the
             *   kink's, so the controller's reduction is the right answer.
             * - the full jump to the root is made once per step; a later rejected attempt
             *   takes min(root, controller), so every retry shrinks h by at least the
             *   controller's factor (>= 1 / safety) and the loop ends in an accepted step,
             *   or at hmin / max_reject with CORE_E_NOCONV when the problem really is bad. */
            o->ev(o->ctx, o->t + h, o->ynew, o->g1);
            int any = 0;
            for (size_t k = 0; k < o->n_ev; k++)
                any |= crosses(o->g0[k], o->g1[k]);
            if (any) {
                int k = -1;
                dense_prepare(o, h);
                double hr = find_event(o, o->t, h, tmin, &k, NULL) - o->t;
                if (k >= 0 && hr < h - tmin) {
                    o->h = root_retried ? fmin(hr, hctl) : hr;
                    root_retried = 1;
                }
            }
        }
        if (tries + 1 >= p->max_reject)
            return core_err_set(err, CORE_E_NOCONV, __func__,
                                "%d rejected steps in a row at t = %.17g", p->max_reject, o->t);
    }
}

double core_ode_t(const core_ode *ode)
{
    return ode->t;
}
double core_ode_t_prev(const core_ode *ode)
{
    return ode->t_prev;
}
const double *core_ode_y(const core_ode *ode)
{
    return ode->y;
}
const double *core_ode_f(const core_ode *ode)
{
    return ode->f;
}
double core_ode_h(const core_ode *ode)
{
    return ode->h;
}
void core_ode_get_stats(const core_ode *ode, core_ode_stats *out)
{
    *out = ode->st;
}

core_code core_ode_coefficients(core_ode_method method, core_ode_coeffs *out, core_err *err)
{
    memset(out, 0, sizeof *out);
    if (method == CORE_ODE_DOPRI5) {
        out->stages = 7;
        out->c = DP5_C;
        out->a = DP5_A;
        out->b = DP5_B;
        out->e = DP5_E;
        return CORE_OK;
    }
    if (method == CORE_ODE_DOP853) {
        out->stages = S853_EXT;
        out->c = C853;
        out->a = &A853[0][0];
        out->b = B853;
        out->e = ER853;
        out->e3 = E3_853;
        out->d = &D853[0][0];
        return CORE_OK;
    }
    return core_err_set(err, CORE_E_INVALID, __func__, "unknown integration method %d",
                        (int)method);
}
