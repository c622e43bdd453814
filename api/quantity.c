/* api/quantity.c — quantity strings with units to numbers (see api/quantity.h).
 *
 * The field table below is the one place that knows each field's dimension; the parsers
 * (api/unit.c, api/request*.c, api/measurement.c, api/bearing_*.c) keep reading plain
 * numbers with api/json_check.c. No globals (STYLE T1): the ut_system is the caller's. */
#include "api/quantity.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/json_check.h"
#include "core/mem.h"

/* ---- dimensions ---------------------------------------------------------------------- */

/* UDUNITS-2 treats angles as dimensionless, so rad/s, rpm, Hz and 1/min are all "per time"
 * to it: "5 Hz" would become 47.7 rpm (5 rad/s) where a rotor engineer means 300 rpm
 * (5 rev/s), and "300 1/min" (the German spelling of rpm) 2865 rpm. Rotational speeds
 * therefore need an angle in their unit and refuse hertz; frequencies refuse angle units
 * (names_rotation()). */
enum { ROT_NONE = 0, ROT_SPEED = 1, ROT_FREQ = 2, ROT_ANGLE = 3 };

static const api_dim D_LENGTH = {"m", "a length", ROT_NONE};
static const api_dim D_AREA = {"m2", "an area", ROT_NONE};
static const api_dim D_MASS = {"kg", "a mass", ROT_NONE};
static const api_dim D_INERTIA = {"kg.m2", "a moment of inertia", ROT_NONE};
static const api_dim D_FORCE = {"N", "a force", ROT_NONE};
static const api_dim D_STIFF = {"N/m", "a stiffness (force per length)", ROT_NONE};
static const api_dim D_DAMP = {"N.s/m", "a damping coefficient (force per velocity)", ROT_NONE};
static const api_dim D_MODULUS = {"Pa", "a modulus or pressure", ROT_NONE};
static const api_dim D_DENSITY = {"kg/m3", "a density", ROT_NONE};
static const api_dim D_VISCOSITY = {"Pa.s", "a dynamic viscosity", ROT_NONE};
static const api_dim D_CURRENT = {"A/m", "a linear current density", ROT_NONE};
static const api_dim D_TIME = {"s", "a time", ROT_NONE};
static const api_dim D_RATE = {"1/s", "a rate (per second)", ROT_NONE};
static const api_dim D_POWER = {"MW", "a power", ROT_NONE};
static const api_dim D_SPEED = {"rpm", "a rotational speed", ROT_SPEED};
static const api_dim D_FREQ = {"Hz", "a frequency", ROT_FREQ};
static const api_dim D_ANGLE = {"degree", "an angle", ROT_ANGLE}; /* not "30 %" */
static const api_dim D_PER_TIME = {"1/s", "a frequency or rotational speed", ROT_NONE};

/* What a wrongly dimensioned value is, for the message ("got kg (a mass)"). */
static const api_dim *const known_dims[] = {
    &D_LENGTH,  &D_AREA,    &D_MASS,      &D_INERTIA, &D_FORCE, &D_STIFF, &D_DAMP,
    &D_MODULUS, &D_DENSITY, &D_VISCOSITY, &D_CURRENT, &D_TIME,  &D_POWER, &D_PER_TIME};

/* Key suffixes that carry their unit in the name (docs/API.md, STYLE U1), in every document. */
static const struct {
    const char *suffix;
    const api_dim *dim;
} suffixes[] = {{"_rpm", &D_SPEED}, {"_hz", &D_FREQ}, {"_deg", &D_ANGLE}, {"_mw", &D_POWER}};

typedef struct field {
    api_doc doc;
    const char *pattern; /* JSON Pointer; "*" matches one token (an index or a name) */
    const api_dim *dim;
} field;

/* Every SI field of the documents (docs/API.md "Unit definition", "Analyses", "Measurements"),
 * beside the *_rpm / *_hz / *_deg / *_mw members above. First match wins. */
static const field fields[] = {
    /* unit: materials, shaft, rigid bodies */
    {API_DOC_UNIT, "/materials/*/E", &D_MODULUS},
    {API_DOC_UNIT, "/materials/*/G", &D_MODULUS},
    {API_DOC_UNIT, "/materials/*/rho", &D_DENSITY},
    {API_DOC_UNIT, "/shaft/sections/*/length", &D_LENGTH},
    {API_DOC_UNIT, "/shaft/sections/*/outer_diameter", &D_LENGTH},
    {API_DOC_UNIT, "/shaft/sections/*/inner_diameter", &D_LENGTH},
    {API_DOC_UNIT, "/rigid_bodies/*/z", &D_LENGTH},
    {API_DOC_UNIT, "/rigid_bodies/*/mass", &D_MASS},
    {API_DOC_UNIT, "/rigid_bodies/*/Jp", &D_INERTIA},
    {API_DOC_UNIT, "/rigid_bodies/*/Jt", &D_INERTIA},
    {API_DOC_UNIT, "/rigid_bodies/*/unbalance/eccentricity", &D_LENGTH},
    /* bearings: typed coefficients, speed tables, supports, geometries */
    {API_DOC_UNIT, "/bearings/*/z", &D_LENGTH},
    {API_DOC_UNIT, "/bearings/*/k/*/*", &D_STIFF},
    {API_DOC_UNIT, "/bearings/*/c/*/*", &D_DAMP},
    {API_DOC_UNIT, "/bearings/*/m/*/*", &D_MASS},
    {API_DOC_UNIT, "/bearings/*/speed_table/*/k/*/*", &D_STIFF},
    {API_DOC_UNIT, "/bearings/*/speed_table/*/c/*/*", &D_DAMP},
    {API_DOC_UNIT, "/bearings/*/speed_table/*/m/*/*", &D_MASS},
    {API_DOC_UNIT, "/bearings/*/support/k/*/*", &D_STIFF},
    {API_DOC_UNIT, "/bearings/*/support/c/*/*", &D_DAMP},
    {API_DOC_UNIT, "/bearings/*/support/m", &D_MASS},
    {API_DOC_UNIT, "/bearings/*/geometry/diameter", &D_LENGTH},
    {API_DOC_UNIT, "/bearings/*/geometry/length", &D_LENGTH},
    {API_DOC_UNIT, "/bearings/*/geometry/radial_clearance", &D_LENGTH},
    {API_DOC_UNIT, "/bearings/*/geometry/viscosity", &D_VISCOSITY},
    {API_DOC_UNIT, "/bearings/*/geometry/pad_inertia", &D_INERTIA},
    {API_DOC_UNIT, "/bearings/*/geometry/load/force", &D_FORCE},
    {API_DOC_UNIT, "/bearings/*/geometry/load/min_force", &D_FORCE},
    /* generator, turbine, damping */
    {API_DOC_UNIT, "/generator/hub_z", &D_LENGTH},
    {API_DOC_UNIT, "/generator/rim_height", &D_LENGTH},
    {API_DOC_UNIT, "/generator/rim_offset", &D_LENGTH},
    {API_DOC_UNIT, "/generator/air_gap", &D_LENGTH},
    {API_DOC_UNIT, "/generator/magnetic_pull/k_radial", &D_STIFF},
    {API_DOC_UNIT, "/generator/magnetic_pull/k_tangential", &D_STIFF},
    {API_DOC_UNIT, "/generator/magnetic_pull/stator_bore_radius", &D_LENGTH},
    {API_DOC_UNIT, "/generator/magnetic_pull/linear_current_density", &D_CURRENT},
    {API_DOC_UNIT, "/generator/stator_eccentricity/x", &D_LENGTH},
    {API_DOC_UNIT, "/generator/stator_eccentricity/y", &D_LENGTH},
    {API_DOC_UNIT, "/turbine/z", &D_LENGTH},
    {API_DOC_UNIT, "/turbine/radius", &D_LENGTH},
    {API_DOC_UNIT, "/turbine/clearance", &D_LENGTH},
    {API_DOC_UNIT, "/turbine/contact_stiffness", &D_STIFF},
    {API_DOC_UNIT, "/turbine/lateral_force/x", &D_FORCE},
    {API_DOC_UNIT, "/turbine/lateral_force/y", &D_FORCE},
    {API_DOC_UNIT, "/damping/mass_proportional", &D_RATE},
    {API_DOC_UNIT, "/damping/stiffness_proportional", &D_TIME},
    {API_DOC_UNIT, "/operating_speed_range_rpm/min", &D_SPEED}, /* issue 17 */
    {API_DOC_UNIT, "/operating_speed_range_rpm/max", &D_SPEED},
    /* analysis requests (speeds are *_rpm members or the range of "speed_rpm") */
    {API_DOC_REQUEST, "/speed_rpm/from", &D_SPEED},
    {API_DOC_REQUEST, "/speed_rpm/to", &D_SPEED},
    {API_DOC_REQUEST, "/stiffness/from",
     &D_STIFF}, /* ucs, frf (api/analysis/design/design_int.h) */
    {API_DOC_REQUEST, "/stiffness/to", &D_STIFF},
    {API_DOC_REQUEST, "/frequency_hz/from", &D_FREQ},
    {API_DOC_REQUEST, "/frequency_hz/to", &D_FREQ},
    {API_DOC_REQUEST, "/section/outer_radius", &D_LENGTH},
    {API_DOC_REQUEST, "/section/inner_radius", &D_LENGTH},
    {API_DOC_REQUEST, "/section/E", &D_MODULUS},
    /* measurement metadata (the channels' calibration) */
    {API_DOC_MEASUREMENT, "/channels/*/E", &D_MODULUS},
    {API_DOC_MEASUREMENT, "/channels/*/area", &D_AREA},
    {API_DOC_MEASUREMENT, "/channels/*/k", &D_FORCE},
};

int api_ptr_match(const char *pattern, const char *ptr)
{
    const char *p = pattern, *q = ptr;
    while (*p == '/' && *q == '/') {
        p++;
        q++;
        const char *pe = strchr(p, '/'), *qe = strchr(q, '/');
        size_t pn = pe ? (size_t)(pe - p) : strlen(p), qn = qe ? (size_t)(qe - q) : strlen(q);
        if (!(pn == 1 && *p == '*') && (pn != qn || memcmp(p, q, pn) != 0))
            return 0;
        p += pn;
        q += qn;
    }
    return *p == '\0' && *q == '\0';
}

const api_dim *api_quantity_field(api_doc kind, const char *ptr)
{
    if (!ptr)
        return NULL;
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        if (fields[i].doc == kind && api_ptr_match(fields[i].pattern, ptr))
            return fields[i].dim;
    const char *last = strrchr(ptr, '/');
    size_t n = last ? strlen(last) : 0;
    for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; i++) {
        size_t k = strlen(suffixes[i].suffix);
        if (n > k + 1 && strcmp(last + n - k, suffixes[i].suffix) == 0)
            return suffixes[i].dim;
    }
    return NULL;
}

/* ---- conversion ------------------------------------------------------------------------ */

core_code api_quantity_system_extend(ut_system *sys)
{
    /* "deg" is how this API spells degrees (*_deg members); UDUNITS-2 knows "degree", "°" */
    ut_unit *deg = ut_get_unit_by_name(sys, "degree");
    if (!deg)
        return CORE_E_NOMEM;
    ut_status st = ut_map_symbol_to_unit("deg", UT_ASCII, deg);
    ut_free(deg);
    /* "rev" for revolutions ("rev/s"), as "rpm" is one per minute */
    ut_unit *rev = ut_get_unit_by_name(sys, "revolution");
    if (st == UT_SUCCESS && rev)
        st = ut_map_symbol_to_unit("rev", UT_ASCII, rev);
    ut_free(rev);
    return st == UT_SUCCESS && rev ? CORE_OK : CORE_E_NOMEM;
}

/* Identifiers in a unit text: 1 when one names hertz ("Hz", "kHz", "hertz"), 2 when one
 * names an angle or a rotation ("rad", "deg", "rpm", "rev", "°", ...). Bit-or of both. */
static int names_rotation(const char *u)
{
    static const char *const angles[] = {
        "rad",   "radian", "radians",    "deg",         "degree",   "degrees",    "rpm",
        "rps",   "rev",    "revolution", "revolutions", "rotation", "rotations",  "turn",
        "turns", "cycle",  "cycles",     "circle",      "arcdeg",   "arc_degree", "grade"};
    int got = 0;
    for (const char *p = u; *p;) {
        if (!isalpha((unsigned char)*p) && *p != '_') {
            if ((unsigned char)p[0] == 0xc2 && (unsigned char)p[1] == 0xb0) /* U+00B0 ° */
                got |= 2;
            p++;
            continue;
        }
        const char *s = p;
        while (isalpha((unsigned char)*p) || *p == '_')
            p++;
        size_t n = (size_t)(p - s);
        if ((n >= 2 && memcmp(p - 2, "Hz", 2) == 0) || (n >= 5 && memcmp(p - 5, "hertz", 5) == 0))
            got |= 1;
        for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++)
            if (strlen(angles[i]) == n && memcmp(angles[i], s, n) == 0)
                got |= 2;
    }
    return got;
}

/* "1000 mm": the number (plain decimal: sign, digits, point, exponent — no hex, inf or nan,
 * independent of the locale) and the rest, the unit. 0 when there is no number. */
static int split_quantity(const char *text, double *value, const char **unit)
{
    const char *p = text;
    char num[64];
    size_t n = 0;
    while (*p == ' ')
        p++;
    const char *s = p;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0;
    while (isdigit((unsigned char)*p))
        p++, digits++;
    if (*p == '.')
        for (p++; isdigit((unsigned char)*p); p++)
            digits++;
    if (!digits)
        return 0;
    if ((*p == 'e' || *p == 'E') &&
        (isdigit((unsigned char)p[1]) ||
         ((p[1] == '+' || p[1] == '-') && isdigit((unsigned char)p[2])))) {
        p += 2;
        while (isdigit((unsigned char)*p))
            p++;
    }
    n = (size_t)(p - s);
    if (n >= sizeof num)
        return 0;
    memcpy(num, s, n);
    num[n] = '\0';
    *value = strtod(num, NULL);
    while (*p == ' ')
        p++;
    *unit = p;
    return isfinite(*value);
}

/* 1 when a converts to b by a scale (and offset): UDUNITS-2's ut_are_convertible also says
 * yes for reciprocals (s and Hz, m and 1/m), which would turn "5 Hz" into 0.2 s. */
static int same_dimension(const ut_unit *a, const ut_unit *b)
{
    if (!ut_are_convertible(a, b))
        return 0;
    ut_unit *q = ut_divide(a, b);
    int same = q && ut_is_dimensionless(q);
    ut_free(q);
    return same;
}

/* The name of what unit u is ("a mass"), "" when none of the known dimensions. */
static const char *dimension_of(ut_system *sys, const ut_unit *u)
{
    for (size_t i = 0; i < sizeof known_dims / sizeof known_dims[0]; i++) {
        ut_unit *k = ut_parse(sys, known_dims[i]->unit, UT_ASCII);
        int same = k && same_dimension(u, k);
        ut_free(k);
        if (same)
            return known_dims[i]->what;
    }
    return "";
}

core_code api_quantity_convert(
    ut_system *sys, const api_dim *dim, const char *text, double *out, char *msg, size_t cap)
{
    double v = 0;
    const char *us = NULL;
    if (!sys || !dim || !text || !split_quantity(text, &v, &us) || !*us) {
        snprintf(msg, cap,
                 "must be a number or %s with its unit such as \"1.5 %s\" (got \"%.40s\")",
                 dim ? dim->what : "a quantity", dim ? dim->unit : "m", text ? text : "");
        return API_E_SCHEMA;
    }
    /* UDUNITS-2 reads numbers in a unit as factors: "1 000 mm" would be 1 x (0 mm) = 0 and
     * "2 3 m" 6 m. One number, then a unit that starts with a letter (or "1/", "°", "µ", "%") */
    if (isdigit((unsigned char)us[0]) && !(us[0] == '1' && us[1] == '/')) {
        snprintf(msg, cap, "must be one number and a unit such as \"1.5 %s\" (got \"%.40s\")",
                 dim->unit, text);
        return API_E_SCHEMA;
    }
    char ubuf[128];
    snprintf(ubuf, sizeof ubuf, "%s", us);
    for (size_t n = strlen(ubuf); n > 0 && ubuf[n - 1] == ' ';)
        ubuf[--n] = '\0'; /* ut_parse refuses trailing blanks */
    ut_unit *from = ut_parse(sys, ubuf, UT_UTF8);
    if (!from) {
        snprintf(msg, cap, "unknown unit \"%.40s\" (UDUNITS-2 syntax, e.g. \"%s\")", ubuf,
                 dim->unit);
        return API_E_SCHEMA;
    }
    ut_unit *to = ut_parse(sys, dim->unit, UT_ASCII);
    cv_converter *cv = to && same_dimension(from, to) ? ut_get_converter(from, to) : NULL;
    core_code rc = CORE_OK;
    int rot = names_rotation(ubuf);
    if (!cv) {
        const char *got = dimension_of(sys, from);
        snprintf(msg, cap, "expected %s (%s), got %.40s%s%s%s", dim->what, dim->unit, ubuf,
                 got[0] ? " (" : "", got, got[0] ? ")" : "");
        rc = API_E_SCHEMA;
    } else if (dim->rotation == ROT_SPEED && (rot & 1 || !(rot & 2))) {
        snprintf(msg, cap,
                 "a rotational speed needs an angle in its unit: rpm, rev/s or rad/s (got "
                 "\"%.40s\"; UDUNITS-2 counts Hz and 1/min as radians, not revolutions, per "
                 "time)",
                 ubuf);
        rc = API_E_SCHEMA;
    } else if (dim->rotation == ROT_ANGLE && !(rot & 2)) {
        snprintf(msg, cap, "an angle needs an angle unit: deg, rad or ° (got \"%.40s\")", ubuf);
        rc = API_E_SCHEMA;
    } else if (dim->rotation == ROT_FREQ && (rot & 2)) {
        snprintf(msg, cap,
                 "a frequency is given in Hz (cycles per time), not as an angular speed (got "
                 "\"%.40s\")",
                 ubuf);
        rc = API_E_SCHEMA;
    } else {
        double x = cv_convert_double(cv, v);
        if (isfinite(x)) {
            *out = x;
        } else {
            snprintf(msg, cap, "\"%.40s\" is out of range once converted to %s", text, dim->unit);
            rc = API_E_SCHEMA;
        }
    }
    cv_free(cv);
    ut_free(to);
    ut_free(from);
    return rc;
}

/* ---- documents ------------------------------------------------------------------------- */

typedef struct walk {
    ut_system *sys;
    api_doc kind;
    api_report *rep;
    long n;
    int oom;
    const api_dim *param; /* a sweep parameter's: the dimension of the unit field it sets */
} walk;

/* A sweep request's parameter {"pointer" | "pointers": [...], "from", "to" | "values"} sets
 * numbers of the unit: its values have the dimension of the (first) unit field named. */
static const api_dim *sweep_param_dim(const cJSON *param)
{
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(param, "pointer");
    if (!cJSON_IsString(p))
        p = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(param, "pointers"), 0);
    return cJSON_IsString(p) ? api_quantity_field(API_DOC_UNIT, p->valuestring) : NULL;
}

static int is_sweep_value(const char *ptr)
{
    return api_ptr_match("/parameters/*/values/*", ptr) ||
           api_ptr_match("/parameters/*/from", ptr) || api_ptr_match("/parameters/*/to", ptr);
}

static void resolve_item(walk *w, cJSON *item, const char *ptr)
{
    if (cJSON_IsString(item) && item->valuestring) {
        const api_dim *dim = api_quantity_field(w->kind, ptr);
        if (!dim && w->kind == API_DOC_REQUEST && w->param && is_sweep_value(ptr))
            dim = w->param;
        if (!dim)
            return; /* not dimensional: the parser says "must be a number" */
        if (!w->sys) {
            api_report_add(w->rep, API_E_SCHEMA, ptr,
                           "quantities with units are unavailable here (no UDUNITS-2 unit "
                           "database was loaded): give %s as a plain number in %s",
                           dim->what, dim->unit);
            return;
        }
        double v = 0;
        char msg[sizeof(((core_err *)0)->detail)];
        if (api_quantity_convert(w->sys, dim, item->valuestring, &v, msg, sizeof msg) != CORE_OK) {
            api_report_add(w->rep, API_E_SCHEMA, ptr, "%s", msg);
            return;
        }
        /* in place: the item keeps its key and position, and nothing is allocated */
        cJSON_free(item->valuestring);
        item->valuestring = NULL;
        item->type = (item->type & cJSON_StringIsConst) | cJSON_Number;
        cJSON_SetNumberValue(item, v);
        w->n++;
        return;
    }
    if (!cJSON_IsObject(item) && !cJSON_IsArray(item))
        return;
    if (w->kind == API_DOC_REQUEST && api_ptr_match("/parameters/*", ptr))
        w->param = sweep_param_dim(item);
    size_t i = 0;
    for (cJSON *c = item->child; c && !w->oom; c = c->next, i++) {
        if (cJSON_IsNumber(c) || cJSON_IsBool(c) || cJSON_IsNull(c))
            continue; /* no pointer to build: sample arrays hold millions of numbers */
        char cp[API_PTR_MAX];
        if (cJSON_IsObject(item))
            api_ptr_key(cp, ptr, c->string ? c->string : "");
        else
            api_ptr_index(cp, ptr, i);
        resolve_item(w, c, cp);
    }
}

long api_quantity_resolve(ut_system *sys, api_doc kind, cJSON *root, api_report *rep)
{
    walk w = {sys, kind, rep, 0, 0, NULL};
    if (root)
        resolve_item(&w, root, "");
    if (w.oom) {
        api_report_add(rep, CORE_E_NOMEM, "", "out of memory while converting quantities");
        return -1;
    }
    return w.n;
}

core_code api_quantity_resolve_text(ut_system *sys,
                                    api_doc kind,
                                    const char *body,
                                    size_t len,
                                    char **out,
                                    size_t *out_len,
                                    api_report *rep)
{
    *out = NULL;
    *out_len = 0;
    size_t n0 = rep->n + rep->n_dropped;
    cJSON *root = api_json_parse(body, len, rep);
    if (!root)
        return rep->code;
    long n = api_quantity_resolve(sys, kind, root, rep);
    core_code rc = rep->n + rep->n_dropped != n0 ? rep->code : CORE_OK;
    if (rc == CORE_OK && n > 0) {
        char *text = cJSON_PrintUnformatted(root);
        size_t k = text ? strlen(text) : 0;
        *out = text ? core_malloc(k + 1) : NULL;
        if (*out) {
            memcpy(*out, text, k + 1);
            *out_len = k;
        } else {
            rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory while converting quantities");
        }
        cJSON_free(text);
    }
    cJSON_Delete(root);
    return rc;
}
