/* api/ross_import.c — ROSS rotor files to hydrorotor units (api/ross.h), and the helpers import
 * and export share (api/ross_int.h).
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
 * Export (api/ross_export.c) writes the unit's mesh as ROSS elements. */
#include "api/ross.h"
#include "api/ross_int.h"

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

void api_ross_warn(rctx *c, const char *ptr, const char *fmt, ...)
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
            api_ross_warn(c, p, "field '%.60s' is not mapped", m->string);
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

/* The sections of one ROSS position: its nl concentric layers el[0 .. nl) of length L, in
 * `steps` uniform steps (rms diameters of a taper), each one section of the outer and inner
 * envelope with an equivalent material (rho A, E I, G A per length kept). 0 on error. */
static int layer_sections(rctx *c,
                          const shaft_el *el,
                          size_t nl,
                          double L,
                          size_t steps,
                          cJSON *mats,
                          cJSON *secs,
                          const char *p)
{
    for (size_t st = 0; st < steps; st++) {
        double t0 = (double)st / (double)steps, t1 = (double)(st + 1) / (double)steps;
        double od = 0, id = INFINITY, EI = 0, GA = 0, rA = 0;
        char base[80] = "";
        for (size_t k = 0; k < nl; k++) {
            const cJSON *e = el[k].item;
            double E, G, rho;
            const char *mname;
            if (!layer_material(c, e, el[k].ptr, &E, &G, &rho, &mname))
                return 0;
            double o = rms_taper(num(e, "odl"), num(e, "odr"), t0, t1);
            double d = rms_taper(num(e, "idl"), num(e, "idr"), t0, t1);
            double A = CORE_PI / 4 * (o * o - d * d), In = CORE_PI / 64 * (pow(o, 4) - pow(d, 4));
            od = fmax(od, o);
            id = fmin(id, d);
            EI += E * In;
            GA += G * A;
            rA += rho * A;
            size_t bl = strlen(base);
            snprintf(base + bl, sizeof base - bl, "%s%.30s", k > 0 ? " + " : "", mname);
        }
        double A = CORE_PI / 4 * (od * od - id * id), In = CORE_PI / 64 * (pow(od, 4) - pow(id, 4));
        char mbuf[96];
        const char *mat =
            material_entry(c, mats, base, EI / In, GA / A, rA / A, mbuf, sizeof mbuf, p);
        if (!mat || !add_section(secs, L / (double)steps, od, id, mat)) {
            c->oom |= mat != NULL;
            return 0;
        }
    }
    return 1;
}

/* What a shaft element carries that is not modelled: warnings; counts its shear_effects into
 * *n_shear and clears *same_damping when its alpha, beta differ from the first element's. */
static void element_notes(
    rctx *c, const shaft_el *el, double alpha0, double beta0, size_t *n_shear, int *same_damping)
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
    const cJSON *e = el->item;
    const char *pk = el->ptr;
    *n_shear += cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "shear_effects"));
    if (num(e, "axial_force") != 0 && !isnan(num(e, "axial_force")))
        api_ross_warn(c, pk, "axial_force %g N is not modelled (no axial preload)",
                      num(e, "axial_force"));
    if (num(e, "torque") != 0 && !isnan(num(e, "torque")))
        api_ross_warn(c, pk, "torque %g N m is not modelled", num(e, "torque"));
    if (cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(e, "rotary_inertia")))
        api_ross_warn(c, pk, "rotary_inertia false: hydrorotor always includes the rotary inertia");
    if (cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(e, "gyroscopic")))
        api_ross_warn(c, pk, "gyroscopic false: hydrorotor always includes the gyroscopic matrix");
    const cJSON *sm = cJSON_GetObjectItemCaseSensitive(e, "shear_method_calc");
    if (cJSON_IsString(sm) && strcmp(sm->valuestring, "cowper") != 0)
        api_ross_warn(c, pk,
                      "shear_method_calc '%.30s': hydrorotor's own shear coefficient is used",
                      sm->valuestring);
    double a = num(e, "alpha"), b = num(e, "beta");
    if (!(a == alpha0 || (isnan(a) && isnan(alpha0))) ||
        !(b == beta0 || (isnan(b) && isnan(beta0))))
        *same_damping = 0;
    unknown_members(c, e, pk, known);
}

/* The shaft: sections, materials, theory, damping; node positions into z (one more than
 * the number of ROSS element positions). Shaft elements sharing an n are concentric layers of
 * one position (ROSS adds their matrices): they become one section from the smallest inner to
 * the largest outer diameter with an equivalent material that keeps mass (rho A), bending
 * (E I) and shear (G A) stiffness per length (rotary inertia and the shear coefficient are then
 * approximate: a warning says so). Returns the number of positions, 0 on error. */
static size_t import_shaft(rctx *c, const shaft_el *el, size_t n, cJSON *unit, double *z)
{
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
        if (!layer_sections(c, el + i, g - i, L, steps, mats, secs, p))
            return 0;
        n_sections += steps;
        if (taper)
            api_ross_warn(
                c, p,
                "tapered element mapped to %d uniform sections of equal length with the rms "
                "diameters of each quarter (exact mass)",
                ROSS_TAPER_STEPS);
        if (g - i > 1)
            api_ross_warn(
                c, p,
                "%zu concentric layers at n = %zu combined into one section with an equivalent "
                "material (mass, E I and G A per length exact; rotary inertia and shear "
                "coefficient approximate)",
                g - i, pos);
        z[pos + 1] = z[pos] + L;
        for (size_t k = i; k < g; k++)
            element_notes(c, &el[k], alpha0, beta0, &n_shear, &same_damping);
        i = g;
    }
    cJSON_AddStringToObject(shaft, "theory", n_shear == 0 ? "euler-bernoulli" : "timoshenko");
    if (n_shear != 0 && n_shear != n)
        api_ross_warn(c, "",
                      "shear_effects differs between shaft elements: Timoshenko beams throughout");
    double a = isnan(alpha0) ? 0 : alpha0, b = isnan(beta0) ? 0 : beta0;
    if (same_damping && (a != 0 || b != 0)) {
        cJSON *d = cJSON_AddObjectToObject(unit, "damping");
        if (!d || !cJSON_AddNumberToObject(d, "mass_proportional", a) ||
            !cJSON_AddNumberToObject(d, "stiffness_proportional", b))
            c->oom = 1;
        api_ross_warn(c, "",
                      "the shaft elements' alpha, beta became the unit's proportional damping, "
                      "which acts on the whole structure (bearings included), not the shaft alone");
    } else if (!same_damping) {
        api_ross_warn(c, "",
                      "alpha, beta differ between shaft elements: not modelled (no damping added)");
    }
    return pos;
}

const char *const api_ross_coef_keys[12] = {"kxx", "kxy", "kyx", "kyy", "cxx", "cxy",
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
            v[i] = coef_at(b, api_ross_coef_keys[4 * q + i], r);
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
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(b, api_ross_coef_keys[q]);
        for (size_t r = 0; r < rows; r++)
            if (!isfinite(coef_at(b, api_ross_coef_keys[q], r)) ||
                (cJSON_IsArray(v) && (size_t)cJSON_GetArraySize(v) != rows)) {
                char p[API_PTR_MAX];
                api_ptr_key(p, ptr, api_ross_coef_keys[q]);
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
                api_ross_warn(c, p, "axial coefficient not modelled (lateral model)");
                break;
            }
    if (!is_null_or_absent(b, "n_link"))
        api_ross_warn(c, ptr,
                      "n_link (a bearing on a support node) is not mapped: the bearing acts to "
                      "ground; give the unit's bearing a support instead");
    if (strcmp(cls, "SealElement") == 0)
        api_ross_warn(c, ptr, "seal mapped as a bearing to ground with its coefficients");
    if (rows > 1)
        api_ross_warn(c, ptr,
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
        api_ross_warn(c, "/parameters",
                      "min_w, max_w do not form a range holding rated_w: not mapped");
    }
    const cJSON *m;
    cJSON_ArrayForEach(m, par)
    {
        if (strcmp(m->string, "rated_w") && strcmp(m->string, "min_w") &&
            strcmp(m->string, "max_w")) {
            char p[API_PTR_MAX];
            api_ptr_key(p, "/parameters", m->string);
            api_ross_warn(c, p, "parameter '%.60s' is not mapped", m->string);
        }
    }
}

/* Print doc into *out and warn into *warn_out, consuming both; on failure neither is set. */
core_code api_ross_take_both(cJSON *doc, char **out, cJSON *warn, char **warn_out, api_report *rep)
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

/* The elements of doc other than the shaft: disks into bodies, bearings and seals into
 * bearings (z: the n_z node positions), every other class a warning. CORE_OK, a cap's error,
 * or CORE_E_NOMEM with c->oom set. */
static core_code import_elements(
    rctx *c, const cJSON *doc, const double *z, size_t n_z, cJSON *bodies, cJSON *bearings)
{
    size_t n_drawing = 0;
    const cJSON *m;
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
            api_ross_warn(c, p, "not an element: not mapped");
        } else if (strcmp(cls, "DiskElement") == 0) {
            if (cJSON_GetArraySize(bodies) >= API_MAX_BODIES) {
                return api_report_add(c->rep, CORE_E_LIMIT, p, "more than %d disks",
                                      API_MAX_BODIES);
            }
            import_disk(c, m, p, z, n_z, bodies);
        } else if (strcmp(cls, "BearingElement") == 0 || strcmp(cls, "SealElement") == 0) {
            if (cJSON_GetArraySize(bearings) >= API_MAX_BEARINGS) {
                return api_report_add(c->rep, CORE_E_LIMIT, p, "more than %d bearings and seals",
                                      API_MAX_BEARINGS);
            }
            import_bearing(c, m, p, cls, z, n_z, bearings);
        } else {
            api_ross_warn(c, p, "element class '%.40s' is not mapped (no hydrorotor equivalent)",
                          cls[0] ? cls : m->string);
        }
        if (c->oom)
            return CORE_E_NOMEM;
    }
    if (n_drawing)
        api_ross_warn(c, "",
                      "color and scale_factor of %zu elements are drawing settings: not mapped",
                      n_drawing);
    return CORE_OK;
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
    rc = import_elements(&c, doc, z, n_pos + 1, bodies, bearings);
    if (rc == CORE_E_NOMEM && c.oom)
        goto oom;
    if (rc != CORE_OK)
        goto out;
    if (rep->n || rep->n_dropped) {
        rc = rep->code;
        goto out;
    }
    if (c.oom)
        goto oom;
    rc = api_ross_take_both(unit, unit_json, c.warn, warnings_json, rep);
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
