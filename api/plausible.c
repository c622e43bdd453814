/* api/plausible.c — the plausible ranges of a hydro unit's values (see api/plausible.h).
 *
 * One table, each range with its reason. A value outside is worth a second look, not a
 * refusal: test rigs, prototypes and unusual machines exist, so the limits are wide and a
 * warning never changes a result. Most slips they catch are units (millimetres typed as
 * metres, kN/m as N/m); quantities with units (api/quantity.h) are the cure. */
#include "api/plausible.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/json_check.h"
#include "core/mem.h"

typedef struct range {
    api_doc doc;
    const char *pattern; /* JSON Pointer pattern, "*" one token (api_ptr_match) */
    double lo, hi;       /* plausible: lo <= v <= hi */
    int zero_ok;         /* 0 is a modelling choice here (a massless material), not a slip */
    const char *unit;    /* for the message */
    const char *reason;
} range;

#define SPEED_REASON                                                                               \
    "hydro units run at 50-1000 rpm; 3000 rpm is the synchronous speed of a two-pole machine "     \
    "on a 50 Hz grid, above any hydro generator"
#define STIFF_REASON                                                                               \
    "oil-film, bracket and support stiffnesses of hydro units lie near 1e7-1e10 N/m; outside "     \
    "1e5-1e12 N/m is usually a unit slip (kN/m, N/mm)"

static const range ranges[] = {
    {API_DOC_UNIT, "/shaft/sections/*/outer_diameter", 0.01, 10, 0, "m",
     "hydro-unit shafts are 0.1-3 m thick; over 10 m (or under 10 mm) is usually millimetres "
     "typed as metres (or the reverse)"},
    {API_DOC_UNIT, "/shaft/sections/*/inner_diameter", 0, 10, 0, "m",
     "a bore over 10 m is wider than any hydro-unit shaft"},
    {API_DOC_UNIT, "/shaft/sections/*/length", 0.001, 50, 0, "m",
     "whole hydro-unit shafts are 5-30 m long; a section over 50 m (or under 1 mm) is a unit slip"},
    {API_DOC_UNIT, "/materials/*/rho", 1000, 20000, 1, "kg/m3",
     "structural materials lie between light alloys (2700) and tungsten (19300 kg/m3); 0 is "
     "accepted as a massless material whose masses sit in rigid bodies"},
    {API_DOC_UNIT, "/materials/*/E", 1e9, 1e12, 0, "Pa",
     "steel is 2.1e11 Pa; below 1 GPa or above 1 TPa is usually MPa or GPa typed as Pa"},
    {API_DOC_UNIT, "/bearings/*/k/0/0", 1e5, 1e12, 0, "N/m", STIFF_REASON},
    {API_DOC_UNIT, "/bearings/*/k/1/1", 1e5, 1e12, 0, "N/m", STIFF_REASON},
    {API_DOC_UNIT, "/bearings/*/speed_table/*/k/0/0", 1e5, 1e12, 0, "N/m", STIFF_REASON},
    {API_DOC_UNIT, "/bearings/*/speed_table/*/k/1/1", 1e5, 1e12, 0, "N/m", STIFF_REASON},
    {API_DOC_UNIT, "/bearings/*/support/k/0/0", 1e5, 1e12, 0, "N/m", STIFF_REASON},
    {API_DOC_UNIT, "/bearings/*/support/k/1/1", 1e5, 1e12, 0, "N/m", STIFF_REASON},
    {API_DOC_UNIT, "/rigid_bodies/*/mass", 0, 5e6, 0, "kg",
     "the heaviest generator rotors weigh about 2000 t; over 5000 t is a unit slip"},
    {API_DOC_UNIT, "/rigid_bodies/*/unbalance/eccentricity", 0, 0.01, 0, "m",
     "balance grades give hydro rotors eccentricities of micrometres to a millimetre; over "
     "10 mm is a unit slip"},
    {API_DOC_UNIT, "/generator/air_gap", 0.001, 0.1, 0, "m", "generator air gaps are 10-40 mm"},
    {API_DOC_UNIT, "/turbine/clearance", 0, 0.05, 0, "m",
     "runner seal and band clearances are 0.5-5 mm"},
    {API_DOC_UNIT, "/rated_speed_rpm", 0, 3000, 0, "rpm", SPEED_REASON},
    {API_DOC_UNIT, "/bearings/*/speed_table/*/speed_rpm", 0, 3000, 0, "rpm", SPEED_REASON},
    {API_DOC_REQUEST, "/speed_rpm", 0, 3000, 0, "rpm", SPEED_REASON},
    {API_DOC_REQUEST, "/speed_rpm/to", 0, 3000, 0, "rpm", SPEED_REASON},
    {API_DOC_REQUEST, "/speed_end_rpm", 0, 3000, 0, "rpm", SPEED_REASON},
    {API_DOC_REQUEST, "/analysis/speed_rpm", 0, 3000, 0, "rpm", SPEED_REASON},
};

static const char *const doc_names[] = {"unit", "request", "measurement"};

typedef struct pwalk {
    api_doc kind;
    cJSON *out;
    long n;
    int oom;
} pwalk;

static void push(pwalk *w, const char *ptr, double v, const char *msg)
{
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddStringToObject(o, "document", doc_names[w->kind]) ||
        !cJSON_AddStringToObject(o, "pointer", ptr) || !cJSON_AddNumberToObject(o, "value", v) ||
        !cJSON_AddStringToObject(o, "message", msg) || !cJSON_AddItemToArray(w->out, o)) {
        cJSON_Delete(o);
        w->oom = 1;
        return;
    }
    w->n++;
}

static void warn(pwalk *w, const range *r, const char *ptr, double v)
{
    char msg[512];
    snprintf(msg, sizeof msg, "%g %s is outside the plausible range [%g, %g] %s: %s", v, r->unit,
             r->lo, r->hi, r->unit, r->reason);
    push(w, ptr, v, msg);
}

/* A convention users easily get backwards, said whatever its value: the rim offset's sign.
 * MODEL §5, paper B's sign: rim_offset > 0 is the rim centre below the hub; paper D's
 * "lifted" rim (above the hub) has the opposite sign there (docs/rim_offset.md). */
static void rim_side(pwalk *w, const cJSON *root)
{
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(root, "generator");
    const cJSON *l = cJSON_GetObjectItemCaseSensitive(g, "rim_offset");
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(g, "rim_height");
    if (!cJSON_IsNumber(l) || !isfinite(l->valuedouble) || l->valuedouble == 0.0)
        return;
    double off = l->valuedouble;
    const char *side = off > 0 ? "below" : "above";
    char extent[48], msg[512];
    if (cJSON_IsNumber(h) && fabs(off) > 0.5 * h->valuedouble)
        snprintf(extent, sizeof extent, "the whole rim lies %s it", side);
    else
        snprintf(extent, sizeof extent, "the rim spans the hub level");
    snprintf(msg, sizeof msg,
             "rim centre %.4g m %s the hub (%s); rim_offset > 0 means below the hub (paper B's "
             "sign), a rim lifted above the hub is typed negative (docs/rim_offset.md)",
             fabs(off), side, extent);
    push(w, "/generator/rim_offset", off, msg);
}

static void check_item(pwalk *w, const cJSON *item, const char *ptr)
{
    if (cJSON_IsNumber(item)) {
        double v = item->valuedouble;
        for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++) {
            const range *r = &ranges[i];
            if (r->doc != w->kind || !api_ptr_match(r->pattern, ptr))
                continue;
            if (!(v >= r->lo && v <= r->hi) && !(r->zero_ok && v == 0) && isfinite(v))
                warn(w, r, ptr, v);
            break;
        }
        return;
    }
    if (!cJSON_IsObject(item) && !cJSON_IsArray(item))
        return;
    size_t i = 0;
    for (const cJSON *c = item->child; c && !w->oom; c = c->next, i++) {
        if (cJSON_IsArray(item) && cJSON_IsNumber(c) && i > 1)
            break; /* the table's arrays of numbers are 2x2 matrices: skip sample arrays */
        char cp[API_PTR_MAX];
        if (cJSON_IsObject(item))
            api_ptr_key(cp, ptr, c->string ? c->string : "");
        else
            api_ptr_index(cp, ptr, i);
        check_item(w, c, cp);
    }
}

long api_plausible_check(api_doc kind, const cJSON *root, cJSON *warnings)
{
    pwalk w = {kind, warnings, 0, 0};
    if (root && warnings) {
        check_item(&w, root, "");
        if (kind == API_DOC_UNIT && !w.oom)
            rim_side(&w, root);
    }
    return w.oom ? -1 : w.n;
}

core_code api_plausible_warnings_text(const char *unit_json,
                                      size_t unit_len,
                                      const char *request_json,
                                      size_t request_len,
                                      char **out)
{
    cJSON *arr = cJSON_CreateArray();
    long n = arr ? 0 : -1;
    *out = NULL;
    for (int d = 0; d < 2 && n >= 0; d++) {
        const char *text = d == 0 ? unit_json : request_json;
        size_t len = d == 0 ? unit_len : request_len;
        cJSON *doc = text ? cJSON_ParseWithLength(text, len) : NULL;
        long k = doc ? api_plausible_check(d == 0 ? API_DOC_UNIT : API_DOC_REQUEST, doc, arr) : 0;
        n = k < 0 ? -1 : n + k;
        cJSON_Delete(doc);
    }
    char *text = n > 0 ? cJSON_PrintUnformatted(arr) : NULL;
    if (text && (*out = core_malloc(strlen(text) + 1)) != NULL)
        memcpy(*out, text, strlen(text) + 1);
    cJSON_free(text);
    cJSON_Delete(arr);
    return n < 0 || (n > 0 && !*out) ? CORE_E_NOMEM : CORE_OK;
}

core_code
api_plausible_warnings(const char *unit_json, size_t unit_len, const cJSON *request, cJSON **out)
{
    *out = NULL;
    cJSON *arr = cJSON_CreateArray();
    cJSON *unit = arr && unit_json ? cJSON_ParseWithLength(unit_json, unit_len) : NULL;
    long n = !arr ? -1 : unit ? api_plausible_check(API_DOC_UNIT, unit, arr) : 0;
    long k = n >= 0 && request ? api_plausible_check(API_DOC_REQUEST, request, arr) : 0;
    cJSON_Delete(unit);
    n = n < 0 || k < 0 ? -1 : n + k;
    if (n > 0)
        *out = arr;
    else
        cJSON_Delete(arr);
    return n < 0 ? CORE_E_NOMEM : CORE_OK;
}
