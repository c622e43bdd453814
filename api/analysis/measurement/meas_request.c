/* api/analysis/measurement/meas_request.c — measurement analysis requests (bearing_load, spectrum,
 * shaft_loads, bearing_identification; docs/API.md "Measurements", issue 7) -> api_meas_request.
 *
 * Common members: "type", "measurement_id" or inline "measurement", and for the load-based
 * types "reference_measurement_id" or inline "reference" (the standstill record for the
 * pre-load). Per type:
 *   bearing_load:  "bearings" [names]?, "lowpass_hz" (default 30; 0 = off), "bandpass"
 *                  {"from_hz", "to_hz"}?, "filter_order" (4), "orbit_points" (500),
 *                  "orbit_revolutions" (5)
 *   spectrum:      "channels" [names]?, "bearings" [names]? (derived loads fx, fy),
 *                  "segment" (samples, power of two; default min(2^k <= n, 16384)),
 *                  "overlap" (segment / 2), "mains_hz" (50), "max_peaks" (10),
 *                  "max_freq_hz" (Nyquist), "lowpass_hz" (default 0 for spectra)
 *   shaft_loads:   "section" {"outer_radius", "inner_radius", "E", "nu"} (default: the unit's
 *                  first shaft section)
 *   bearing_identification: "bearing" (required), "lowpass_hz" (8, paper C), "rows" (3),
 *                  "cond_max" (1e3), "stride" (samples between sets; default 1), "bins" (144:
 *                  2.5 degrees) */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/measurement/meas_int.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "core/mem.h"

static const char *const type_names[] = {"bearing_load", "spectrum", "shaft_loads",
                                         "bearing_identification"};

const char *api_meas_type_name(api_meas_type t)
{
    return (size_t)t < 4 ? type_names[t] : "unknown";
}

void api_meas_request_destroy(api_meas_request *r)
{
    if (!r)
        return;
    api_measurement_destroy(r->own_meas);
    api_measurement_destroy(r->own_ref);
    core_free(r);
}

static const char *const common[] = {"type", "measurement_id", "measurement",
                                     "reference_measurement_id", "reference"};
static const char *const load_members[] = {"bearings",     "lowpass_hz",   "bandpass",
                                           "filter_order", "orbit_points", "orbit_revolutions"};
static const char *const spec_members[] = {"channels",    "bearings",   "segment",
                                           "overlap",     "mains_hz",   "max_peaks",
                                           "max_freq_hz", "lowpass_hz", "filter_order"};
static const char *const shaft_members[] = {"section"};
static const char *const ident_members[] = {"bearing", "lowpass_hz", "rows",        "cond_max",
                                            "stride",  "bins",       "filter_order"};

/* "measurement" / "measurement_id" (and the reference pair): one of them. */
static void resolve_record(const cJSON *root,
                           const char *inline_key,
                           const char *id_key,
                           int required,
                           const core_unit *u,
                           const api_measurement *given,
                           api_measurement **own,
                           const api_measurement **use,
                           api_report *rep)
{
    const cJSON *in = cJSON_GetObjectItemCaseSensitive(root, inline_key);
    const cJSON *id = cJSON_GetObjectItemCaseSensitive(root, id_key);
    char p[API_PTR_MAX];
    if (in && id) {
        api_json_error(rep, "", id_key, "give either %s or %s, not both", id_key, inline_key);
        return;
    }
    if (in) {
        api_ptr_key(p, "", inline_key);
        if (api_meas_parse_item(in, p, u, 1, own, rep) == CORE_OK)
            *use = *own;
        return;
    }
    if (id) {
        if (!cJSON_IsNumber(id) || !(id->valuedouble >= 1) ||
            id->valuedouble != floor(id->valuedouble))
            api_json_error(rep, "", id_key, "must be a measurement id (a positive integer)");
        else if (!given)
            api_json_error(rep, "", id_key,
                           "stored measurements are resolved by the server; give the record "
                           "inline as \"%s\" here",
                           inline_key);
        else
            *use = given;
        return;
    }
    if (required)
        api_json_error(rep, "", inline_key, "is required (or %s)", id_key);
}

/* Array of names (each a channel of m, or a bearing of u) into dst. */
static size_t parse_names(const cJSON *root,
                          const char *key,
                          size_t max,
                          char (*dst)[API_MEAS_NAME],
                          const api_measurement *m,
                          const core_unit *u,
                          api_report *rep)
{
    const cJSON *arr = NULL;
    size_t n = 0, i = 0;
    if (api_json_get_array(root, "", key, API_OPTIONAL, max, &arr, &n, rep) != API_GOT_OK)
        return 0;
    char ap[API_PTR_MAX];
    api_ptr_key(ap, "", key);
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        char p[API_PTR_MAX];
        api_ptr_index(p, ap, i);
        if (!cJSON_IsString(e) || !e->valuestring[0] || strlen(e->valuestring) >= API_MEAS_NAME) {
            api_report_add(rep, API_E_SCHEMA, p, "must be a non-empty name");
            continue;
        }
        int ok = 0;
        if (m)
            ok = api_meas_channel_index(m, e->valuestring) != (size_t)-1;
        for (size_t b = 0; u && b < u->n_bearings; b++)
            ok |= strcmp(u->bearings[b].name, e->valuestring) == 0;
        if (!ok)
            api_report_add(rep, API_E_SCHEMA, p, "no %s called '%.60s'", m ? "channel" : "bearing",
                           e->valuestring);
        snprintf(dst[i], API_MEAS_NAME, "%s", e->valuestring);
    }
    return n;
}

/* bearing_load's members: "bandpass", "orbit_points", "orbit_revolutions" (fs: the record's
 * sample rate, 0 when unknown). */
static void
parse_load(const cJSON *root, const core_unit *u, api_meas_request *r, double fs, api_report *rep)
{
    (void)u;
    long v = 0;
    const cJSON *bp = NULL;
    if (api_json_get_object(root, "", "bandpass", API_OPTIONAL, &bp, rep) == API_GOT_OK) {
        static const char *const bpm[] = {"from_hz", "to_hz"};
        api_json_check_members(bp, "/bandpass", bpm, 2, rep);
        api_got a = api_json_get_number(bp, "/bandpass", "from_hz", API_REQUIRED, API_POSITIVE,
                                        &r->band_lo_hz, rep);
        api_got b = api_json_get_number(bp, "/bandpass", "to_hz", API_REQUIRED, API_POSITIVE,
                                        &r->band_hi_hz, rep);
        if (a == API_GOT_OK && b == API_GOT_OK &&
            (!(r->band_hi_hz > r->band_lo_hz) || (fs > 0 && r->band_hi_hz >= fs / 2)))
            api_json_error(rep, "/bandpass", "to_hz",
                           "must be above from_hz and below half the sample rate");
    }
    r->orbit_points = 500;
    if (api_json_get_integer(root, "", "orbit_points", API_OPTIONAL, 16, 20000, &v, rep) ==
        API_GOT_OK)
        r->orbit_points = (size_t)v;
    r->orbit_revolutions = 5;
    api_json_get_number(root, "", "orbit_revolutions", API_OPTIONAL, API_POSITIVE,
                        &r->orbit_revolutions, rep);
}

/* spectrum's members: "channels" (default: every channel but keyphasors, unless "bearings"
 * names loads), "segment", "overlap", "mains_hz", "max_peaks", "max_freq_hz". */
static void parse_spectrum(
    const cJSON *root, const core_unit *u, api_meas_request *r, double fs, api_report *rep)
{
    (void)u;
    (void)fs;
    long v = 0;
    r->n_channels =
        parse_names(root, "channels", API_MAX_CHANNELS, r->channels, r->meas, NULL, rep);
    if (r->meas && !cJSON_HasObjectItem(root, "channels") &&
        !cJSON_HasObjectItem(root, "bearings")) {
        for (size_t i = 0; i < r->meas->n_channels; i++)
            if (r->meas->channels[i].kind != API_CH_KEYPHASOR)
                snprintf(r->channels[r->n_channels++], API_MEAS_NAME, "%s",
                         r->meas->channels[i].name);
    }
    size_t n = r->meas ? r->meas->n_samples : 0, seg = 8;
    while (seg * 2 <= n && seg * 2 <= 16384)
        seg *= 2;
    r->seg_len = seg;
    if (api_json_get_integer(root, "", "segment", API_OPTIONAL, 8, 1L << 20, &v, rep) ==
        API_GOT_OK) {
        r->seg_len = (size_t)v;
        if (r->meas && r->seg_len > n)
            api_json_error(rep, "", "segment", "must not exceed the record's %zu samples (got %zu)",
                           n, r->seg_len);
    }
    r->overlap = r->seg_len / 2;
    if (api_json_get_integer(root, "", "overlap", API_OPTIONAL, 0, 1L << 20, &v, rep) ==
        API_GOT_OK) {
        r->overlap = (size_t)v;
        if (r->overlap >= r->seg_len)
            api_json_error(rep, "", "overlap", "must be less than the segment length");
    }
    r->mains_hz = 50;
    api_json_get_number(root, "", "mains_hz", API_OPTIONAL, API_NONNEG, &r->mains_hz, rep);
    r->max_peaks = 10;
    if (api_json_get_integer(root, "", "max_peaks", API_OPTIONAL, 1, 100, &v, rep) == API_GOT_OK)
        r->max_peaks = (size_t)v;
    api_json_get_number(root, "", "max_freq_hz", API_OPTIONAL, API_POSITIVE, &r->max_freq_hz, rep);
    if (r->meas && r->meas->speed_rpm <= 0)
        api_json_error(rep, "/measurement", "speed_rpm",
                       "must be > 0 for a spectrum (peaks are labelled by running speed)");
}

/* shaft_loads' "section" (default: the unit's first shaft section). */
static void
parse_shaft(const cJSON *root, const core_unit *u, api_meas_request *r, double fs, api_report *rep)
{
    (void)fs;
    const cJSON *sec = NULL;
    r->ro = u->n_sections ? u->sections[0].outer_diameter / 2 : NAN;
    r->ri = u->n_sections ? u->sections[0].inner_diameter / 2 : NAN;
    r->e = u->n_sections ? u->sections[0].E : NAN;
    r->nu = u->n_sections ? u->sections[0].E / (2 * u->sections[0].G) - 1 : NAN;
    if (api_json_get_object(root, "", "section", API_OPTIONAL, &sec, rep) == API_GOT_OK) {
        static const char *const sm[] = {"outer_radius", "inner_radius", "E", "nu"};
        api_json_check_members(sec, "/section", sm, 4, rep);
        api_json_get_number(sec, "/section", "outer_radius", API_REQUIRED, API_POSITIVE, &r->ro,
                            rep);
        r->ri = 0;
        api_json_get_number(sec, "/section", "inner_radius", API_OPTIONAL, API_NONNEG, &r->ri, rep);
        api_json_get_number(sec, "/section", "E", API_REQUIRED, API_POSITIVE, &r->e, rep);
        api_json_get_number(sec, "/section", "nu", API_REQUIRED, API_ANY, &r->nu, rep);
        if (!(r->ri < r->ro))
            api_json_error(rep, "/section", "inner_radius", "must be below outer_radius");
        if (!(r->nu > -1 && r->nu < 0.5))
            api_json_error(rep, "/section", "nu", "must be within (-1, 0.5)");
    }
}

/* bearing_identification's members: "bearing" (required), "rows", "stride", "bins",
 * "cond_max". */
static void parse_identification(
    const cJSON *root, const core_unit *u, api_meas_request *r, double fs, api_report *rep)
{
    (void)fs;
    long v = 0;
    const char *b = NULL;
    if (api_json_get_string(root, "", "bearing", API_REQUIRED, API_MEAS_NAME - 1, &b, rep) ==
        API_GOT_OK) {
        int ok = 0;
        for (size_t i = 0; i < u->n_bearings; i++)
            ok |= strcmp(u->bearings[i].name, b) == 0;
        if (!ok)
            api_json_error(rep, "", "bearing", "the unit has no bearing called '%.60s'", b);
        snprintf(r->bearings[0], API_MEAS_NAME, "%s", b);
        r->n_bearings = 1;
    }
    r->rows = 3;
    if (api_json_get_integer(root, "", "rows", API_OPTIONAL, 3, 100, &v, rep) == API_GOT_OK)
        r->rows = (size_t)v;
    r->stride = 1;
    if (api_json_get_integer(root, "", "stride", API_OPTIONAL, 1, 1L << 24, &v, rep) == API_GOT_OK)
        r->stride = (size_t)v;
    r->bins = 144;
    if (api_json_get_integer(root, "", "bins", API_OPTIONAL, 1, 3600, &v, rep) == API_GOT_OK)
        r->bins = (size_t)v;
    r->cond_max = 1e3;
    api_json_get_number(root, "", "cond_max", API_OPTIONAL, API_POSITIVE, &r->cond_max, rep);
    if (r->meas && r->meas->speed_rpm <= 0)
        api_json_error(rep, "/measurement", "speed_rpm",
                       "must be > 0 (rows are one revolution apart)");
}

/* What tells the four analyses' requests apart, by type (the order of api_meas_type): their own
 * members, the default low-pass (Hz, 0 = none), whether "bearings" lists the unit's bearings,
 * and the parse of the rest. */
typedef struct meas_kind {
    const char *const *own;
    size_t n_own;
    double default_lowpass_hz;
    int reads_bearings;
    void (*parse)(
        const cJSON *root, const core_unit *u, api_meas_request *r, double fs, api_report *rep);
    int load_channels, auto_bearings, single_bearing, spectrum; /* api_meas_request's flags */
} meas_kind;

#define OWN(m) m, sizeof m / sizeof *m
static const meas_kind kinds[] = {
    {OWN(load_members), 30.0, 1, parse_load, 1, 1, 0, 0},
    {OWN(spec_members), 0.0, 1, parse_spectrum, 1, 0, 0, 1},
    {OWN(shaft_members), 0.0, 0, parse_shaft, 0, 0, 0, 0},
    {OWN(ident_members), 8.0, 0, parse_identification, 1, 0, 1, 0},
};

core_code api_meas_request_parse(const cJSON *root,
                                 const api_unit *unit,
                                 const api_measurement *meas,
                                 const api_measurement *ref,
                                 api_meas_request **out,
                                 api_report *rep)
{
    *out = NULL;
    const core_unit *u = api_unit_core(unit);
    size_t n0 = rep->n + rep->n_dropped;
    api_meas_request *r = core_calloc(1, sizeof *r);
    if (!r)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    if (!cJSON_IsObject(root)) {
        api_json_error(rep, "", NULL, "the request must be a JSON object");
        goto done;
    }
    const cJSON *tj = cJSON_GetObjectItemCaseSensitive(root, "type");
    int t = -1;
    for (int i = 0; cJSON_IsString(tj) && i < 4; i++)
        if (strcmp(tj->valuestring, type_names[i]) == 0)
            t = i;
    if (t < 0) {
        api_json_error(rep, "", "type", "is not a measurement analysis");
        goto done;
    }
    r->type = (api_meas_type)t;
    const meas_kind *kind = &kinds[r->type];
    r->load_channels = kind->load_channels;
    r->auto_bearings = kind->auto_bearings;
    r->single_bearing = kind->single_bearing;
    r->spectrum = kind->spectrum;
    const char *allowed[24];
    size_t na = 0;
    for (size_t i = 0; i < 5; i++)
        allowed[na++] = common[i];
    for (size_t i = 0; i < kind->n_own; i++)
        allowed[na++] = kind->own[i];
    api_json_check_members(root, "", allowed, na, rep);

    resolve_record(root, "measurement", "measurement_id", 1, u, meas, &r->own_meas, &r->meas, rep);
    resolve_record(root, "reference", "reference_measurement_id", 0, u, ref, &r->own_ref, &r->ref,
                   rep);
    if (r->meas && r->ref && r->ref->sample_rate_hz <= 0)
        api_json_error(rep, "", "reference", "has no sample rate");

    long v = 0;
    r->filter_order = 4;
    if (api_json_get_integer(root, "", "filter_order", API_OPTIONAL, 1, 8, &v, rep) == API_GOT_OK)
        r->filter_order = (int)v;
    double fs = r->meas ? r->meas->sample_rate_hz : 0;
    r->lowpass_hz = kind->default_lowpass_hz;
    if (api_json_get_number(root, "", "lowpass_hz", API_OPTIONAL, API_NONNEG, &r->lowpass_hz,
                            rep) == API_GOT_OK) {
        r->lowpass_given = 1;
        if (fs > 0 && r->lowpass_hz >= fs / 2)
            api_json_error(rep, "", "lowpass_hz",
                           "must be below half the sample rate (%g Hz; got %g Hz)", fs / 2,
                           r->lowpass_hz);
    }

    if (kind->reads_bearings)
        r->n_bearings = parse_names(root, "bearings", 32, r->bearings, NULL, u, rep);
    kind->parse(root, u, r, fs, rep);
done:
    if (rep->n + rep->n_dropped != n0) {
        api_meas_request_destroy(r);
        return rep->code ? rep->code : API_E_SCHEMA;
    }
    *out = r;
    return CORE_OK;
}
