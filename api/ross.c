/* api/ross.c — ROSS rotor files to and from hydrorotor units (api/ross.h).
 *
 * ROSS's Rotor.save() JSON (ROSS 1.5 / 2.x; read from the ROSS sources, not copied) is one
 * object: "_note", "ross_version", "parameters" {min_w, max_w, rated_w} (rad/s or null), and
 * one member "<Class>_<tag>" per element holding that element's constructor arguments.
 *
 * Import, element by element:
 *   ShaftElement {L, idl, odl, idr, odr, material {name, rho, E, G_s | Poisson}, n, ...}: one
 *     section of one FE element, in the order of n (0, 1, ... consecutive); node n sits at
 *     the sum of the lengths of elements 0 .. n-1 (the top is node 0, api/ross.h). Elements
 *     sharing an n are concentric layers: one section with an equivalent material (E I, G A,
 *     rho A per length kept; import_shaft). A tapered
 *     element (idl != idr or odl != odr) becomes ROSS_TAPER_STEPS uniform sections of equal
 *     length whose diameters are the root mean square of the linear taper over each step, so
 *     mass and rotary inertia per length are exact on average (a documented stepped
 *     equivalent; a warning names the element). shear_effects all true -> Timoshenko, all false
 *     -> Euler-Bernoulli. alpha, beta equal on every element -> the unit's damping
 *     {mass_proportional, stiffness_proportional} (hydrorotor applies them to the whole
 *     structure). axial_force, torque, rotary_inertia false, gyroscopic false, per-element
 *     alpha/beta and shear_method_calc other than Cowper's are not modelled: warnings.
 *   DiskElement {n, m, Id, Ip}: a rigid body at node n (Jt = Id, Jp = Ip).
 *   BearingElement, SealElement {n, kxx .. kyy, cxx .. cyy, mxx .. myy, frequency}: a bearing
 *     at node n (a seal is a linear element to ground like a bearing, often cross-coupled);
 *     coefficients given at several `frequency` values (ROSS evaluates them at the rotor speed,
 *     rad/s) become a speed_table, one value a constant bearing. kzz, czz, mzz (axial) and
 *     n_link (a bearing on a support node) are not modelled: warnings.
 *   parameters: rated_w -> rated_speed_rpm, min_w/max_w -> operating_speed_range_rpm.
 *   Every other class (PointMass, CouplingElement, ball and magnetic bearings saved by their
 *   own parameters, ...) and every unknown field: a warning, never silently dropped; drawing
 *   settings (color, scale_factor) are summarised in one warning.
 * Export writes the unit's mesh as ROSS elements (see api_ross_export). */
#include "api/ross.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/bearing_int.h"
#include "api/job.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/unit.h"
#include "api/units.h"
#include "core/const.h"
#include "core/fe.h"
#include "core/mem.h"

#define ROSS_TAPER_STEPS 4
#define ROSS_VERSION     "2.0.0" /* the format version export writes */

typedef struct rctx {
    api_report *rep;
    cJSON *warn; /* array */
    const char *doc;
    int oom;
} rctx;

static void warn(rctx *c, const char *ptr, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void warn(rctx *c, const char *ptr, const char *fmt, ...)
{
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    cJSON *w = cJSON_CreateObject();
    if (!w || !cJSON_AddStringToObject(w, "document", c->doc) ||
        !cJSON_AddStringToObject(w, "pointer", ptr) ||
        !cJSON_AddStringToObject(w, "message", msg) || !cJSON_AddItemToArray(c->warn, w)) {
        cJSON_Delete(w);
        c->oom = 1;
    }
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static int is_null_or_absent(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return !v || cJSON_IsNull(v);
}

/* ---- import ---------------------------------------------------------------------------- */

typedef struct shaft_el {
    const cJSON *item;
    char ptr[API_PTR_MAX];
    long n;
    size_t idx; /* order in the file: layers of one n keep it */
} shaft_el;

static int shaft_cmp(const void *a, const void *b)
{
    const shaft_el *x = a, *y = b;
    if (x->n != y->n)
        return (x->n > y->n) - (x->n < y->n);
    return (x->idx > y->idx) - (x->idx < y->idx);
}

/* Class name of a member key "<Class>_<tag>" into cls (empty when there is no '_'). */
static void class_of(const char *key, char *cls, size_t n)
{
    const char *u = strchr(key, '_');
    size_t k = u ? (size_t)(u - key) : 0;
    if (k >= n)
        k = n - 1;
    memcpy(cls, key, k);
    cls[k] = '\0';
}

/* Warn about members of obj not in known[] (NULL-terminated); drawing settings excepted. */
static void unknown_members(rctx *c, const cJSON *obj, const char *ptr, const char *const *known)
{
    const cJSON *m;
    cJSON_ArrayForEach(m, obj)
    {
        int ok = strcmp(m->string, "color") == 0 || strcmp(m->string, "scale_factor") == 0 ||
                 strcmp(m->string, "tag") == 0;
        for (size_t i = 0; known[i] && !ok; i++)
            ok = strcmp(m->string, known[i]) == 0;
        if (!ok) {
            char p[API_PTR_MAX];
            api_ptr_key(p, ptr, m->string);
            warn(c, p, "field '%.60s' is not mapped", m->string);
        }
    }
}

/* E, G, rho of a shaft element's ROSS material (G from Poisson when G_s is absent). 0 and an
 * error at ptr/material when they are missing or out of range. */
static int layer_material(
    rctx *c, const cJSON *el, const char *ptr, double *E, double *G, double *rho, const char **name)
{
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(el, "material");
    char p[API_PTR_MAX];
    api_ptr_key(p, ptr, "material");
    if (!cJSON_IsObject(m)) {
        api_json_error(c->rep, p, NULL, "must be a ROSS material {name, rho, E, G_s}");
        return 0;
    }
    double nu = num(m, "Poisson");
    *E = num(m, "E");
    *G = num(m, "G_s");
    *rho = num(m, "rho");
    if (isnan(*G) && !isnan(nu) && *E > 0)
        *G = *E / (2 * (1 + nu));
    if (!(*E > 0) || !(*G > 0) || !(*rho >= 0)) {
        api_json_error(c->rep, p, NULL, "needs E > 0, G_s > 0 (or Poisson) and rho >= 0");
        return 0;
    }
    const cJSON *nm = cJSON_GetObjectItemCaseSensitive(m, "name");
    *name = cJSON_IsString(nm) ? nm->valuestring : "material";
    return 1;
}

/* The entry of mats named after base with E, G, rho (added when new; a name already taken by
 * other values gets a suffix) into name; NULL on error. */
static const char *material_entry(rctx *c,
                                  cJSON *mats,
                                  const char *base,
                                  double E,
                                  double G,
                                  double rho,
                                  char *name,
                                  size_t n,
                                  const char *ptr)
{
    for (int k = 1; k < 1000; k++) {
        if (k == 1)
            snprintf(name, n, "%.50s", base);
        else
            snprintf(name, n, "%.50s (%d)", base, k);
        const cJSON *have = cJSON_GetObjectItemCaseSensitive(mats, name);
        if (!have) {
            cJSON *o = cJSON_CreateObject();
            if (!o || !cJSON_AddNumberToObject(o, "E", E) || !cJSON_AddNumberToObject(o, "G", G) ||
                !cJSON_AddNumberToObject(o, "rho", rho) || !cJSON_AddItemToObject(mats, name, o)) {
                cJSON_Delete(o);
                c->oom = 1;
                return NULL;
            }
            return name;
        }
        if (num(have, "E") == E && num(have, "G") == G && num(have, "rho") == rho)
            return name;
    }
    api_json_error(c->rep, ptr, "material", "too many materials named '%.40s'", base);
    return NULL;
}

static cJSON *add_section(cJSON *secs, double L, double od, double id, const char *mat)
{
    cJSON *s = cJSON_CreateObject();
    if (!s || !cJSON_AddNumberToObject(s, "length", L) ||
        !cJSON_AddNumberToObject(s, "outer_diameter", od) ||
        (id > 0 && !cJSON_AddNumberToObject(s, "inner_diameter", id)) ||
        !cJSON_AddStringToObject(s, "material", mat) ||
        !cJSON_AddNumberToObject(s, "elements", 1) || !cJSON_AddItemToArray(secs, s)) {
        cJSON_Delete(s);
        return NULL;
    }
    return s;
}

/* rms of a linear taper a -> b over [t0, t1] of the unit interval: sqrt(mean of d(t)^2). */
static double rms_taper(double a, double b, double t0, double t1)
{
    double d0 = a + (b - a) * t0, d1 = a + (b - a) * t1;
    return sqrt((d0 * d0 + d0 * d1 + d1 * d1) / 3.0);
}

/* The shaft: sections, materials, theory, damping; node positions into z (n + 1 entries).
 * Returns the number of shaft elements, 0 on error. */
/* The shaft: sections, materials, theory, damping; node positions into z (one more than
 * the number of ROSS element positions). Shaft elements sharing an n are concentric layers of
 * one position (ROSS adds their matrices): they become one section from the smallest inner to
 * the largest outer diameter with an equivalent material that keeps mass (rho A), bending
 * (E I) and shear (G A) stiffness per length (rotary inertia and the shear coefficient are then
 * approximate: a warning says so). Returns the number of positions, 0 on error. */
static size_t import_shaft(rctx *c, const shaft_el *el, size_t n, cJSON *unit, double *z)
{
    static const char *const known[] = {"L",
                                        "idl",
                                        "odl",
                                        "idr",
                                        "odr",
                                        "material",
                                        "n",
                                        "axial_force",
                                        "torque",
                                        "shear_effects",
                                        "rotary_inertia",
                                        "gyroscopic",
                                        "shear_method_calc",
                                        "alpha",
                                        "beta",
                                        NULL};
    cJSON *mats = cJSON_AddObjectToObject(unit, "materials");
    cJSON *shaft = cJSON_AddObjectToObject(unit, "shaft");
    cJSON *secs = shaft ? cJSON_AddArrayToObject(shaft, "sections") : NULL;
    if (!mats || !secs) {
        c->oom = 1;
        return 0;
    }
    size_t n_shear = 0, n_sections = 0, pos = 0;
    double alpha0 = num(el[0].item, "alpha"), beta0 = num(el[0].item, "beta");
    int same_damping = 1;
    z[0] = 0;
    for (size_t i = 0; i < n; pos++) {
        size_t g = i; /* the layers of position pos: el[i .. g) */
        while (g < n && el[g].n == el[i].n)
            g++;
        const char *p = el[i].ptr;
        if (el[i].n != (long)pos) {
            api_json_error(c->rep, p, "n",
                           "shaft elements must be numbered 0, 1, ... (got %ld where %zu was "
                           "expected)",
                           el[i].n, pos);
            return 0;
        }
        double L = num(el[i].item, "L");
        int taper = 0;
        for (size_t k = i; k < g; k++) {
            const cJSON *e = el[k].item;
            double idl = num(e, "idl"), odl = num(e, "odl"), idr = num(e, "idr"),
                   odr = num(e, "odr");
            if (!(num(e, "L") > 0) || num(e, "L") != L || !(odl > 0) || !(odr > 0) ||
                !(idl >= 0 && idl < odl) || !(idr >= 0 && idr < odr)) {
                api_json_error(c->rep, el[k].ptr, NULL,
                               "needs L > 0 (the same for every layer of an n), odl, odr > 0 and "
                               "0 <= idl < odl, 0 <= idr < odr");
                return 0;
            }
            taper |= idl != idr || odl != odr;
        }
        size_t steps = taper ? ROSS_TAPER_STEPS : 1;
        if (n_sections + steps > API_MAX_SECTIONS) {
            api_report_add(c->rep, CORE_E_LIMIT, p,
                           "more than %d shaft sections (a tapered element takes %d)",
                           API_MAX_SECTIONS, ROSS_TAPER_STEPS);
            return 0;
        }
        for (size_t st = 0; st < steps; st++) {
            double t0 = (double)st / (double)steps, t1 = (double)(st + 1) / (double)steps;
            double od = 0, id = INFINITY, EI = 0, GA = 0, rA = 0;
            char base[80] = "";
            for (size_t k = i; k < g; k++) {
                const cJSON *e = el[k].item;
                double E, G, rho;
                const char *mname;
                if (!layer_material(c, e, el[k].ptr, &E, &G, &rho, &mname))
                    return 0;
                double o = rms_taper(num(e, "odl"), num(e, "odr"), t0, t1);
                double d = rms_taper(num(e, "idl"), num(e, "idr"), t0, t1);
                double A = CORE_PI / 4 * (o * o - d * d),
                       In = CORE_PI / 64 * (pow(o, 4) - pow(d, 4));
                od = fmax(od, o);
                id = fmin(id, d);
                EI += E * In;
                GA += G * A;
                rA += rho * A;
                size_t bl = strlen(base);
                snprintf(base + bl, sizeof base - bl, "%s%.30s", k > i ? " + " : "", mname);
            }
            double A = CORE_PI / 4 * (od * od - id * id),
                   In = CORE_PI / 64 * (pow(od, 4) - pow(id, 4));
            char mbuf[96];
            const char *mat =
                material_entry(c, mats, base, EI / In, GA / A, rA / A, mbuf, sizeof mbuf, p);
            if (!mat || !add_section(secs, L / (double)steps, od, id, mat)) {
                c->oom |= mat != NULL;
                return 0;
            }
        }
        n_sections += steps;
        if (taper)
            warn(c, p,
                 "tapered element mapped to %d uniform sections of equal length with the rms "
                 "diameters of each quarter (exact mass)",
                 ROSS_TAPER_STEPS);
        if (g - i > 1)
            warn(c, p,
                 "%zu concentric layers at n = %zu combined into one section with an equivalent "
                 "material (mass, E I and G A per length exact; rotary inertia and shear "
                 "coefficient approximate)",
                 g - i, pos);
        z[pos + 1] = z[pos] + L;
        for (size_t k = i; k < g; k++) {
            const cJSON *e = el[k].item;
            const char *pk = el[k].ptr;
            n_shear += cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "shear_effects"));
            if (num(e, "axial_force") != 0 && !isnan(num(e, "axial_force")))
                warn(c, pk, "axial_force %g N is not modelled (no axial preload)",
                     num(e, "axial_force"));
            if (num(e, "torque") != 0 && !isnan(num(e, "torque")))
                warn(c, pk, "torque %g N m is not modelled", num(e, "torque"));
            if (cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(e, "rotary_inertia")))
                warn(c, pk, "rotary_inertia false: hydrorotor always includes the rotary inertia");
            if (cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(e, "gyroscopic")))
                warn(c, pk, "gyroscopic false: hydrorotor always includes the gyroscopic matrix");
            const cJSON *sm = cJSON_GetObjectItemCaseSensitive(e, "shear_method_calc");
            if (cJSON_IsString(sm) && strcmp(sm->valuestring, "cowper") != 0)
                warn(c, pk, "shear_method_calc '%.30s': hydrorotor's own shear coefficient is used",
                     sm->valuestring);
            double a = num(e, "alpha"), b = num(e, "beta");
            if (!(a == alpha0 || (isnan(a) && isnan(alpha0))) ||
                !(b == beta0 || (isnan(b) && isnan(beta0))))
                same_damping = 0;
            unknown_members(c, e, pk, known);
        }
        i = g;
    }
    cJSON_AddStringToObject(shaft, "theory", n_shear == 0 ? "euler-bernoulli" : "timoshenko");
    if (n_shear != 0 && n_shear != n)
        warn(c, "", "shear_effects differs between shaft elements: Timoshenko beams throughout");
    double a = isnan(alpha0) ? 0 : alpha0, b = isnan(beta0) ? 0 : beta0;
    if (same_damping && (a != 0 || b != 0)) {
        cJSON *d = cJSON_AddObjectToObject(unit, "damping");
        if (!d || !cJSON_AddNumberToObject(d, "mass_proportional", a) ||
            !cJSON_AddNumberToObject(d, "stiffness_proportional", b))
            c->oom = 1;
        warn(c, "",
             "the shaft elements' alpha, beta became the unit's proportional damping, "
             "which acts on the whole structure (bearings included), not the shaft alone");
    } else if (!same_damping) {
        warn(c, "", "alpha, beta differ between shaft elements: not modelled (no damping added)");
    }
    return pos;
}

static const char *const coef_keys[12] = {"kxx", "kxy", "kyx", "kyy", "cxx", "cxy",
                                          "cyx", "cyy", "mxx", "mxy", "myx", "myy"};

/* Coefficient key of a bearing at row r: the number, or entry r of an array (NaN if absent). */
static double coef_at(const cJSON *b, const char *key, size_t r)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(b, key);
    if (cJSON_IsNumber(v))
        return v->valuedouble;
    if (cJSON_IsArray(v)) {
        const cJSON *e = cJSON_GetArrayItem(v, (int)r);
        return cJSON_IsNumber(e) ? e->valuedouble : NAN;
    }
    return !v || cJSON_IsNull(v) ? 0.0 : NAN; /* absent: 0 (ROSS's default) */
}

static cJSON *matrix(const double v[4])
{
    cJSON *m = cJSON_CreateArray(), *r0 = cJSON_CreateDoubleArray(v, 2),
          *r1 = cJSON_CreateDoubleArray(v + 2, 2);
    if (!m || !r0 || !r1 || !cJSON_AddItemToArray(m, r0)) {
        cJSON_Delete(m);
        cJSON_Delete(r0);
        cJSON_Delete(r1);
        return NULL;
    }
    if (!cJSON_AddItemToArray(m, r1)) {
        cJSON_Delete(m);
        cJSON_Delete(r1);
        return NULL;
    }
    return m;
}

/* k, c, m (and m only when nonzero) of row r into obj. 0 on OOM. */
static int add_kcm(cJSON *obj, const cJSON *b, size_t r)
{
    static const char *const names[3] = {"k", "c", "m"};
    for (int q = 0; q < 3; q++) {
        double v[4];
        int any = 0;
        for (int i = 0; i < 4; i++) {
            v[i] = coef_at(b, coef_keys[4 * q + i], r);
            any |= v[i] != 0;
        }
        if (q == 2 && !any)
            continue;
        cJSON *m = matrix(v);
        if (!m || !cJSON_AddItemToObject(obj, names[q], m)) {
            cJSON_Delete(m);
            return 0;
        }
    }
    return 1;
}

static void import_bearing(rctx *c,
                           const cJSON *b,
                           const char *ptr,
                           const char *cls,
                           const double *z,
                           size_t n_nodes,
                           cJSON *bearings)
{
    static const char *const known[] = {
        "n",   "n_link", "kxx", "kxy", "kyx", "kyy", "kzz", "cxx",       "cxy",          "cyx",
        "cyy", "czz",    "mxx", "mxy", "myx", "myy", "mzz", "frequency", "seal_leakage", NULL};
    double nd = num(b, "n");
    if (!(nd >= 0) || nd != floor(nd) || nd >= (double)n_nodes) {
        api_json_error(c->rep, ptr, "n", "must be a node of the shaft, 0 to %zu", n_nodes - 1);
        return;
    }
    const cJSON *fr = cJSON_GetObjectItemCaseSensitive(b, "frequency");
    size_t rows = cJSON_IsArray(fr) ? (size_t)cJSON_GetArraySize(fr) : 1;
    if (rows == 0 || rows > API_MAX_SPEED_TABLE) {
        api_report_add(c->rep, rows ? CORE_E_LIMIT : API_E_SCHEMA, ptr,
                       "frequency must list 1 to %d values", API_MAX_SPEED_TABLE);
        return;
    }
    for (int q = 0; q < 12; q++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(b, coef_keys[q]);
        for (size_t r = 0; r < rows; r++)
            if (!isfinite(coef_at(b, coef_keys[q], r)) ||
                (cJSON_IsArray(v) && (size_t)cJSON_GetArraySize(v) != rows)) {
                char p[API_PTR_MAX];
                api_ptr_key(p, ptr, coef_keys[q]);
                api_json_error(c->rep, p, NULL,
                               "must be a number or a list of %zu numbers (one per frequency)",
                               rows);
                return;
            }
    }
    cJSON *o = cJSON_CreateObject();
    const cJSON *tag = cJSON_GetObjectItemCaseSensitive(b, "tag");
    if (!o || !cJSON_AddItemToArray(bearings, o)) {
        cJSON_Delete(o);
        c->oom = 1;
        return;
    }
    if (cJSON_IsString(tag))
        cJSON_AddStringToObject(o, "name", tag->valuestring);
    cJSON_AddNumberToObject(o, "z", z[(size_t)nd]);
    if (rows == 1) {
        c->oom |= !add_kcm(o, b, 0);
    } else {
        cJSON *tab = cJSON_AddArrayToObject(o, "speed_table");
        for (size_t r = 0; tab && r < rows; r++) {
            const cJSON *f = cJSON_GetArrayItem(fr, (int)r);
            const cJSON *f0 = r ? cJSON_GetArrayItem(fr, (int)r - 1) : NULL;
            if (!cJSON_IsNumber(f) || !(f->valuedouble >= 0) ||
                (f0 && !(f->valuedouble > f0->valuedouble))) {
                char p[API_PTR_MAX], pp[API_PTR_MAX];
                api_ptr_key(p, ptr, "frequency");
                api_ptr_index(pp, p, r);
                api_json_error(c->rep, pp, NULL, "must be ascending rotor speeds >= 0 (rad/s)");
                return;
            }
            cJSON *row = cJSON_CreateObject();
            if (!row || !cJSON_AddItemToArray(tab, row)) {
                cJSON_Delete(row);
                c->oom = 1;
                return;
            }
            cJSON_AddNumberToObject(row, "speed_rpm", api_rad_s_to_rpm(f->valuedouble));
            c->oom |= !add_kcm(row, b, r);
        }
        c->oom |= !tab;
    }
    const char *ax[3] = {"kzz", "czz", "mzz"};
    for (int q = 0; q < 3; q++)
        for (size_t r = 0; r < rows; r++)
            if (coef_at(b, ax[q], r) != 0 && !isnan(coef_at(b, ax[q], r))) {
                char p[API_PTR_MAX];
                api_ptr_key(p, ptr, ax[q]);
                warn(c, p, "axial coefficient not modelled (lateral model)");
                break;
            }
    if (!is_null_or_absent(b, "n_link"))
        warn(c, ptr,
             "n_link (a bearing on a support node) is not mapped: the bearing acts to "
             "ground; give the unit's bearing a support instead");
    if (strcmp(cls, "SealElement") == 0)
        warn(c, ptr, "seal mapped as a bearing to ground with its coefficients");
    if (rows > 1)
        warn(c, ptr,
             "coefficients at %zu rotor speeds ('frequency', rad/s) became a speed_table "
             "(linear in speed, clamped at the ends)",
             rows);
    unknown_members(c, b, ptr, known);
}

static void import_disk(
    rctx *c, const cJSON *d, const char *ptr, const double *z, size_t n_nodes, cJSON *bodies)
{
    static const char *const known[] = {"n", "m", "Id", "Ip", NULL};
    double nd = num(d, "n"), m = num(d, "m"), Id = num(d, "Id"), Ip = num(d, "Ip");
    if (!(nd >= 0) || nd != floor(nd) || nd >= (double)n_nodes) {
        api_json_error(c->rep, ptr, "n", "must be a node of the shaft, 0 to %zu", n_nodes - 1);
        return;
    }
    if (!(m >= 0) || !(Id >= 0) || !(Ip >= 0)) {
        api_json_error(c->rep, ptr, NULL, "needs m, Id, Ip >= 0");
        return;
    }
    cJSON *o = cJSON_CreateObject();
    const cJSON *tag = cJSON_GetObjectItemCaseSensitive(d, "tag");
    if (!o || !cJSON_AddItemToArray(bodies, o)) {
        cJSON_Delete(o);
        c->oom = 1;
        return;
    }
    if (cJSON_IsString(tag))
        cJSON_AddStringToObject(o, "name", tag->valuestring);
    if (!cJSON_AddNumberToObject(o, "z", z[(size_t)nd]) || !cJSON_AddNumberToObject(o, "mass", m) ||
        !cJSON_AddNumberToObject(o, "Jp", Ip) || !cJSON_AddNumberToObject(o, "Jt", Id))
        c->oom = 1;
    unknown_members(c, d, ptr, known);
}

static void import_parameters(rctx *c, const cJSON *par, cJSON *unit)
{
    if (!cJSON_IsObject(par))
        return;
    double rated = num(par, "rated_w"), lo = num(par, "min_w"), hi = num(par, "max_w");
    if (rated > 0)
        cJSON_AddNumberToObject(unit, "rated_speed_rpm", api_rad_s_to_rpm(rated));
    if (lo > 0 && hi >= lo && (!(rated > 0) || (rated >= lo && rated <= hi))) {
        cJSON *r = cJSON_AddObjectToObject(unit, "operating_speed_range_rpm");
        if (!r || !cJSON_AddNumberToObject(r, "min", api_rad_s_to_rpm(lo)) ||
            !cJSON_AddNumberToObject(r, "max", api_rad_s_to_rpm(hi)))
            c->oom = 1;
    } else if (lo > 0 || hi > 0) {
        warn(c, "/parameters", "min_w, max_w do not form a range holding rated_w: not mapped");
    }
    const cJSON *m;
    cJSON_ArrayForEach(m, par)
    {
        if (strcmp(m->string, "rated_w") && strcmp(m->string, "min_w") &&
            strcmp(m->string, "max_w")) {
            char p[API_PTR_MAX];
            api_ptr_key(p, "/parameters", m->string);
            warn(c, p, "parameter '%.60s' is not mapped", m->string);
        }
    }
}

/* Print doc into *out and warn into *warn_out, consuming both; on failure neither is set. */
static core_code take_both(cJSON *doc, char **out, cJSON *warn, char **warn_out, api_report *rep)
{
    core_err e;
    core_err_clear(&e);
    if (api_json_print_take(doc, out, "ross", &e) == CORE_OK &&
        api_json_print_take(warn, warn_out, "ross", &e) == CORE_OK)
        return CORE_OK;
    if (*out == NULL)
        cJSON_Delete(warn);
    api_free(*out);
    *out = NULL;
    return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
}

core_code api_ross_import(
    const char *ross, size_t len, char **unit_json, char **warnings_json, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    *unit_json = *warnings_json = NULL;
    rctx c = {rep, cJSON_CreateArray(), "ross", 0};
    cJSON *unit = cJSON_CreateObject();
    shaft_el *el = NULL;
    double *z = NULL;
    core_code rc = CORE_OK;
    cJSON *doc = api_json_parse(ross, len, rep);
    if (!doc) {
        rc = rep->code;
        goto out;
    }
    if (!c.warn || !unit)
        goto oom;
    if (!cJSON_IsObject(doc)) {
        rc = api_report_add(rep, API_E_SCHEMA, "", "a ROSS rotor file is a JSON object");
        goto out;
    }
    size_t n_shaft = 0, n_members = (size_t)cJSON_GetArraySize(doc);
    el = core_calloc(n_members ? n_members : 1, sizeof *el);
    if (!el)
        goto oom;
    const cJSON *m;
    cJSON_ArrayForEach(m, doc)
    {
        char cls[64];
        class_of(m->string, cls, sizeof cls);
        if (strcmp(cls, "ShaftElement") == 0) {
            el[n_shaft].item = m;
            api_ptr_key(el[n_shaft].ptr, "", m->string);
            double n = num(m, "n");
            el[n_shaft].n = n >= 0 && n == floor(n) && n < 1e6 ? (long)n : -1;
            el[n_shaft].idx = n_shaft;
            n_shaft++;
        }
    }
    if (n_shaft == 0) {
        rc = api_report_add(rep, API_E_SCHEMA, "", "no ShaftElement: not a ROSS rotor file");
        goto out;
    }
    if (n_shaft > API_MAX_ELEMENTS) {
        rc = api_report_add(rep, CORE_E_LIMIT, "", "%zu shaft elements exceed the cap of %d",
                            n_shaft, API_MAX_ELEMENTS);
        goto out;
    }
    qsort(el, n_shaft, sizeof *el, shaft_cmp);
    z = core_malloc((n_shaft + 1) * sizeof *z);
    if (!z)
        goto oom;
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(doc, "ross_version");
    char desc[200];
    snprintf(desc, sizeof desc,
             "Imported from a ROSS %.20s Rotor.save() file: z is ROSS's axial position from node "
             "0 (the top)",
             cJSON_IsString(ver) ? ver->valuestring : "(unknown version)");
    cJSON_AddStringToObject(unit, "name", "ROSS rotor");
    cJSON_AddStringToObject(unit, "description", desc);
    import_parameters(&c, cJSON_GetObjectItemCaseSensitive(doc, "parameters"), unit);
    size_t n_pos = import_shaft(&c, el, n_shaft, unit, z);
    if (!n_pos) {
        rc = c.oom ? CORE_E_NOMEM : rep->code;
        goto out;
    }
    cJSON *bodies = cJSON_AddArrayToObject(unit, "rigid_bodies");
    cJSON *bearings = cJSON_AddArrayToObject(unit, "bearings");
    if (!bodies || !bearings)
        goto oom;
    size_t n_drawing = 0;
    cJSON_ArrayForEach(m, doc)
    {
        char cls[64], p[API_PTR_MAX];
        class_of(m->string, cls, sizeof cls);
        api_ptr_key(p, "", m->string);
        n_drawing += cJSON_GetObjectItemCaseSensitive(m, "color") != NULL;
        if (strcmp(cls, "ShaftElement") == 0 || strcmp(m->string, "ross_version") == 0 ||
            strcmp(m->string, "parameters") == 0 || m->string[0] == '_')
            continue;
        if (!cJSON_IsObject(m)) {
            warn(&c, p, "not an element: not mapped");
        } else if (strcmp(cls, "DiskElement") == 0) {
            if (cJSON_GetArraySize(bodies) >= API_MAX_BODIES) {
                rc = api_report_add(rep, CORE_E_LIMIT, p, "more than %d disks", API_MAX_BODIES);
                goto out;
            }
            import_disk(&c, m, p, z, n_pos + 1, bodies);
        } else if (strcmp(cls, "BearingElement") == 0 || strcmp(cls, "SealElement") == 0) {
            if (cJSON_GetArraySize(bearings) >= API_MAX_BEARINGS) {
                rc = api_report_add(rep, CORE_E_LIMIT, p, "more than %d bearings and seals",
                                    API_MAX_BEARINGS);
                goto out;
            }
            import_bearing(&c, m, p, cls, z, n_pos + 1, bearings);
        } else {
            warn(&c, p, "element class '%.40s' is not mapped (no hydrorotor equivalent)",
                 cls[0] ? cls : m->string);
        }
        if (c.oom)
            goto oom;
    }
    if (n_drawing)
        warn(&c, "", "color and scale_factor of %zu elements are drawing settings: not mapped",
             n_drawing);
    if (rep->n || rep->n_dropped) {
        rc = rep->code;
        goto out;
    }
    if (c.oom)
        goto oom;
    rc = take_both(unit, unit_json, c.warn, warnings_json, rep);
    unit = c.warn = NULL;
    if (rc == CORE_OK) { /* the unit must be a valid hydrorotor unit (positions, names, caps) */
        api_unit *u = NULL;
        rc = api_unit_parse(*unit_json, strlen(*unit_json), &u, rep);
        api_unit_destroy(u);
    }
    goto out;
oom:
    api_report_init(rep);
    rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
out:
    if (rc != CORE_OK) {
        api_free(*unit_json);
        api_free(*warnings_json);
        *unit_json = *warnings_json = NULL;
    }
    cJSON_Delete(c.warn);
    cJSON_Delete(unit);
    cJSON_Delete(doc);
    core_free(el);
    core_free(z);
    return rc;
}

/* ---- export ---------------------------------------------------------------------------- */

/* A ROSS coefficient: the constant, or the list over the speed table's rows. */
static cJSON *coef_value(const core_bearing *b, int q, int i, int j)
{
    if (b->n_table == 0) {
        const double(*mm)[2] = q == 0 ? b->coef.k : q == 1 ? b->coef.c : b->coef.m;
        return cJSON_CreateNumber(mm[i][j]);
    }
    cJSON *a = cJSON_CreateArray();
    for (size_t r = 0; a && r < b->n_table; r++) {
        const double(*mm)[2] = q == 0 ? b->table[r].k : q == 1 ? b->table[r].c : b->table[r].m;
        cJSON *v = cJSON_CreateNumber(mm[i][j]);
        if (!v || !cJSON_AddItemToArray(a, v)) {
            cJSON_Delete(v);
            cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

static int add_item(cJSON *o, const char *k, cJSON *v)
{
    if (!v || !cJSON_AddItemToObject(o, k, v)) {
        cJSON_Delete(v);
        return 0;
    }
    return 1;
}

static cJSON *null_or(double v)
{
    return v > 0 ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

core_code api_ross_export(
    const char *unit, size_t len, char **ross_json, char **warnings_json, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    *ross_json = *warnings_json = NULL;
    api_unit *au = NULL;
    core_model *model = NULL;
    core_code rc = api_unit_parse(unit, len, &au, rep);
    if (rc != CORE_OK)
        return rc;
    core_err e;
    core_err_clear(&e);
    rctx c = {rep, cJSON_CreateArray(), "unit", 0};
    cJSON *doc = cJSON_CreateObject();
    rc = core_model_create(api_unit_core(au), &model, &e);
    if (rc != CORE_OK) {
        api_report_add(rep, rc, "", "%s", e.detail);
        goto out;
    }
    if (!c.warn || !doc)
        goto oom;
    const core_unit *u = api_unit_core(au);
    int ok = cJSON_AddStringToObject(doc, "_note",
                                     "Written by hydrorotor export ross from a hydrorotor unit; "
                                     "node 0 is the unit's top (z = 0).") != NULL &&
             cJSON_AddStringToObject(doc, "ross_version", ROSS_VERSION) != NULL;
    double lo, hi, runaway;
    api_unit_design_speeds(au, &lo, &hi, &runaway);
    cJSON *par = cJSON_AddObjectToObject(doc, "parameters");
    ok = ok && par && add_item(par, "min_w", null_or(api_rpm_to_rad_s(lo))) &&
         add_item(par, "max_w", null_or(api_rpm_to_rad_s(hi))) &&
         add_item(par, "rated_w", null_or(u->rated_speed));
    if (runaway > 0)
        warn(&c, "/runaway_speed_rpm", "ROSS has no runaway speed: not exported");
    size_t nn = core_model_n_nodes(model);
    int timo = u->theory == CORE_THEORY_TIMOSHENKO;
    if (u->damping_mass != 0 || u->damping_stiffness != 0)
        warn(&c, "/damping",
             "proportional damping written as every shaft element's alpha, beta: ROSS applies it "
             "to the shaft only, hydrorotor to the whole structure");
    for (size_t i = 0; ok && i + 1 < nn; i++) {
        double z0 = core_model_node_z(model, i), z1 = core_model_node_z(model, i + 1);
        double mid = 0.5 * (z0 + z1), acc = 0;
        const core_section *s = &u->sections[0];
        for (size_t k = 0; k < u->n_sections; k++) {
            s = &u->sections[k];
            if (mid < acc + s->length)
                break;
            acc += s->length;
        }
        char key[96], tag[64], mname[64];
        snprintf(tag, sizeof tag, "ShaftElement %zu", i);
        snprintf(key, sizeof key, "ShaftElement_%s", tag);
        snprintf(mname, sizeof mname, "E %.6g rho %.6g", s->E, s->rho);
        cJSON *o = cJSON_AddObjectToObject(doc, key);
        cJSON *mat = o ? cJSON_AddObjectToObject(o, "material") : NULL;
        ok = mat && cJSON_AddNumberToObject(o, "L", z1 - z0) &&
             cJSON_AddNumberToObject(o, "idl", s->inner_diameter) &&
             cJSON_AddNumberToObject(o, "odl", s->outer_diameter) &&
             cJSON_AddNumberToObject(o, "idr", s->inner_diameter) &&
             cJSON_AddNumberToObject(o, "odr", s->outer_diameter) &&
             cJSON_AddStringToObject(mat, "name", mname) &&
             cJSON_AddNumberToObject(mat, "rho", s->rho) &&
             cJSON_AddNumberToObject(mat, "E", s->E) && cJSON_AddNumberToObject(mat, "G_s", s->G) &&
             cJSON_AddNumberToObject(o, "n", (double)i) &&
             cJSON_AddNumberToObject(o, "axial_force", 0) &&
             cJSON_AddNumberToObject(o, "torque", 0) &&
             cJSON_AddBoolToObject(o, "shear_effects", timo) &&
             cJSON_AddBoolToObject(o, "rotary_inertia", 1) &&
             cJSON_AddBoolToObject(o, "gyroscopic", 1) &&
             cJSON_AddStringToObject(o, "shear_method_calc", "cowper") &&
             cJSON_AddStringToObject(o, "tag", tag) &&
             cJSON_AddNumberToObject(o, "alpha", u->damping_mass) &&
             cJSON_AddNumberToObject(o, "beta", u->damping_stiffness);
    }
    for (size_t b = 0; ok && b < u->n_bodies; b++) {
        const core_rigid_body *rb = &u->bodies[b];
        char key[96], tag[64], p[API_PTR_MAX];
        snprintf(tag, sizeof tag, "%s", rb->name[0] ? rb->name : "Disk");
        if (!rb->name[0])
            snprintf(tag, sizeof tag, "Disk %zu", b);
        snprintf(key, sizeof key, "DiskElement_%s", tag);
        cJSON *o = cJSON_AddObjectToObject(doc, key);
        ok = o && cJSON_AddNumberToObject(o, "n", (double)core_model_body_node(model, b)) &&
             cJSON_AddNumberToObject(o, "m", rb->mass) &&
             cJSON_AddNumberToObject(o, "Id", rb->jt) && cJSON_AddNumberToObject(o, "Ip", rb->jp) &&
             cJSON_AddStringToObject(o, "tag", tag) &&
             cJSON_AddNumberToObject(o, "scale_factor", 1);
        snprintf(p, sizeof p, "/rigid_bodies/%zu/unbalance", b);
        if (rb->unb_eccentricity > 0)
            warn(&c, p, "ROSS rotors carry no unbalance: not exported");
    }
    for (size_t b = 0; ok && b < u->n_bearings; b++) {
        const core_bearing *br = &u->bearings[b];
        char key[96], tag[64], p[API_PTR_MAX];
        snprintf(tag, sizeof tag, "%s", br->name);
        if (!br->name[0])
            snprintf(tag, sizeof tag, "Bearing %zu", b);
        snprintf(key, sizeof key, "BearingElement_%s", tag);
        snprintf(p, sizeof p, "/bearings/%zu", b);
        if (br->geometry && !api_unit_bearing_typed(au, b)) {
            warn(&c, p,
                 "a bearing computed from its geometry has no fixed coefficients: not "
                 "exported (export its bearing_coefficients result as a speed_table)");
            continue;
        }
        if (br->geometry)
            warn(&c, p, "the typed coefficients beside the geometry were exported");
        if (br->has_support)
            warn(&c, p, "the bearing support is not exported: the bearing acts to ground");
        cJSON *o = cJSON_AddObjectToObject(doc, key);
        ok = o && cJSON_AddNumberToObject(o, "n", (double)core_model_bearing_node(model, b)) &&
             cJSON_AddNullToObject(o, "n_link");
        for (int q = 0; ok && q < 3; q++)
            for (int i = 0; ok && i < 2; i++)
                for (int j = 0; ok && j < 2; j++)
                    ok = add_item(o, coef_keys[4 * q + 2 * i + j], coef_value(br, q, i, j));
        if (ok && br->n_table) {
            cJSON *f = cJSON_AddArrayToObject(o, "frequency");
            for (size_t r = 0; ok && f && r < br->n_table; r++)
                ok = cJSON_AddItemToArray(f, cJSON_CreateNumber(br->table[r].omega));
            ok = ok && f;
        } else if (ok) {
            ok = cJSON_AddNullToObject(o, "frequency") != NULL;
        }
        ok = ok && cJSON_AddStringToObject(o, "tag", tag) &&
             cJSON_AddNumberToObject(o, "scale_factor", 1);
    }
    if (ok && u->has_generator)
        warn(&c, "/generator",
             "the magnetic pull has no ROSS element: not exported (the rotor's "
             "mass is the rigid bodies')");
    if (ok && u->has_turbine)
        warn(&c, "/turbine", "the runner's rub model has no ROSS element: not exported");
    if (!ok || c.oom)
        goto oom;
    rc = take_both(doc, ross_json, c.warn, warnings_json, rep);
    doc = c.warn = NULL;
    goto out;
oom:
    api_report_init(rep);
    rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
out:
    if (rc != CORE_OK) {
        api_free(*ross_json);
        *ross_json = NULL;
    }
    cJSON_Delete(c.warn);
    cJSON_Delete(doc);
    core_model_destroy(model);
    api_unit_destroy(au);
    return rc;
}

core_code api_ross_merge_warnings(char **warnings, const char *more)
{
    cJSON *a = cJSON_Parse(*warnings ? *warnings : "[]"), *b = cJSON_Parse(more);
    if (!cJSON_IsArray(a) || !cJSON_IsArray(b)) {
        cJSON_Delete(a);
        cJSON_Delete(b);
        return CORE_E_NOMEM;
    }
    while (b->child) {
        cJSON *e = cJSON_DetachItemViaPointer(b, b->child);
        cJSON_AddItemToArray(a, e);
    }
    cJSON_Delete(b);
    char *out = NULL;
    if (api_json_print_take(a, &out, "warnings", NULL) != CORE_OK)
        return CORE_E_NOMEM;
    api_free(*warnings);
    *warnings = out;
    return CORE_OK;
}
