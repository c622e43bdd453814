/* api/measurement.c — measurement records: JSON / CSV parsing with validation, stored
 * metadata, raw CSV and preview (see api/measurement.h). */
#include "api/measurement.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/buf.h"
#include "api/job.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/record_int.h"
#include "core/mem.h"

static const char *const kind_names[] = {
    "spoke_strain",         "temperature_strain", "load_cell",
    "displacement",         "shaft_strain_axial", "shaft_strain_torsion",
    "shaft_strain_bending", "keyphasor"};
#define N_KINDS (sizeof kind_names / sizeof kind_names[0])

const char *api_channel_kind_name(api_channel_kind kind)
{
    return (size_t)kind < N_KINDS ? kind_names[kind] : "unknown";
}

size_t api_meas_channel_index(const api_measurement *m, const char *name)
{
    for (size_t i = 0; m && name && i < m->n_channels; i++)
        if (strcmp(m->channels[i].name, name) == 0)
            return i;
    return (size_t)-1;
}

void api_measurement_destroy(api_measurement *m)
{
    if (!m)
        return;
    for (size_t i = 0; m->channels && i < m->n_channels; i++)
        core_free(m->channels[i].samples);
    core_free(m->channels);
    core_free(m->notes);
    core_free(m);
}

/* ---- parsing -------------------------------------------------------------------------- */

static const char *const record_members[] = {
    "title",          "time",     "speed_rpm", "power_mw", "excitation", "notes",
    "sample_rate_hz", "channels", "id",        "unit_id",  "created_at", "n_samples"};
static const char *const channel_members[] = {
    "name", "kind", "bearing", "angle_deg", "inclination_deg", "E", "area", "k", "samples"};

static int unit_has_bearing(const core_unit *u, const char *name)
{
    for (size_t i = 0; i < u->n_bearings; i++)
        if (strcmp(u->bearings[i].name, name) == 0)
            return 1;
    return 0;
}

/* Optional number member: NAN when absent; errors added to rep. */
static double opt_num(const cJSON *o, const char *ptr, const char *key, api_sign s, api_report *rep)
{
    double v = NAN;
    if (api_json_get_number(o, ptr, key, API_OPTIONAL, s, &v, rep) != API_GOT_OK)
        return NAN;
    return v;
}

/* One channel's description (and samples when with_samples). n_expect: the sample count of
 * the first channel ((size_t)-1 before it). Returns the sample count, 0 on error. */
static size_t parse_channel(const cJSON *c,
                            const char *ptr,
                            const core_unit *u,
                            int with_samples,
                            size_t values_left,
                            api_channel *ch,
                            api_report *rep)
{
    const char *s = NULL;
    size_t n0 = rep->n + rep->n_dropped;
    if (!cJSON_IsObject(c)) {
        api_json_error(rep, ptr, NULL, "must be an object");
        return 0;
    }
    api_json_check_members(c, ptr, channel_members, with_samples ? 9 : 8, rep);
    if (api_json_get_string(c, ptr, "name", API_REQUIRED, sizeof ch->name - 1, &s, rep) ==
        API_GOT_OK) {
        if (!s[0])
            api_json_error(rep, ptr, "name", "must not be empty");
        else if (strchr(s, ',') || strchr(s, '"') || strchr(s, '\n') || strchr(s, '\r'))
            api_json_error(rep, ptr, "name",
                           "must not contain commas, quotes or line breaks "
                           "(it is a CSV column name)");
        else if (s[0] == ' ' || s[0] == '\t' || s[strlen(s) - 1] == ' ' || s[strlen(s) - 1] == '\t')
            /* the CSV reader trims header cells, so such a name would not read back */
            api_json_error(rep, ptr, "name",
                           "must not begin or end with a space or tab (it is a CSV column name)");
        snprintf(ch->name, sizeof ch->name, "%s", s);
    }
    s = NULL;
    int kind = -1;
    if (api_json_get_string(c, ptr, "kind", API_REQUIRED, 64, &s, rep) == API_GOT_OK) {
        for (size_t k = 0; k < N_KINDS; k++)
            if (strcmp(s, kind_names[k]) == 0)
                kind = (int)k;
        if (kind < 0)
            api_json_error(rep, ptr, "kind",
                           "must be one of spoke_strain, temperature_strain, load_cell, "
                           "displacement, shaft_strain_axial, shaft_strain_torsion, "
                           "shaft_strain_bending, keyphasor");
    }
    ch->kind = kind < 0 ? API_CH_KEYPHASOR : (api_channel_kind)kind;
    int needs_bearing = kind == API_CH_SPOKE_STRAIN || kind == API_CH_LOAD_CELL ||
                        kind == API_CH_TEMPERATURE_STRAIN || kind == API_CH_DISPLACEMENT;
    int needs_angle =
        kind == API_CH_SPOKE_STRAIN || kind == API_CH_LOAD_CELL || kind == API_CH_DISPLACEMENT;
    s = NULL;
    if (api_json_get_string(c, ptr, "bearing", needs_bearing ? API_REQUIRED : API_OPTIONAL,
                            sizeof ch->bearing - 1, &s, rep) == API_GOT_OK) {
        if (u && !unit_has_bearing(u, s))
            api_json_error(rep, ptr, "bearing", "the unit has no bearing called '%.60s'", s);
        snprintf(ch->bearing, sizeof ch->bearing, "%s", s);
    }
    ch->angle_deg = NAN;
    api_json_get_number(c, ptr, "angle_deg", needs_angle ? API_REQUIRED : API_OPTIONAL, API_ANY,
                        &ch->angle_deg, rep);
    ch->inclination_deg = 0;
    if (api_json_get_number(c, ptr, "inclination_deg", API_OPTIONAL, API_ANY, &ch->inclination_deg,
                            rep) == API_GOT_OK &&
        !(fabs(ch->inclination_deg) < 90))
        api_json_error(rep, ptr, "inclination_deg", "must be within (-90, 90)");
    ch->e = NAN;
    ch->area = NAN;
    ch->k = NAN;
    int spoke = kind == API_CH_SPOKE_STRAIN;
    api_json_get_number(c, ptr, "E", spoke ? API_REQUIRED : API_OPTIONAL, API_POSITIVE, &ch->e,
                        rep);
    api_json_get_number(c, ptr, "area", spoke ? API_REQUIRED : API_OPTIONAL, API_POSITIVE,
                        &ch->area, rep);
    api_json_get_number(c, ptr, "k", kind == API_CH_LOAD_CELL ? API_REQUIRED : API_OPTIONAL,
                        API_POSITIVE, &ch->k, rep);
    if (!with_samples)
        return rep->n + rep->n_dropped == n0 ? 1 : 0;

    const cJSON *arr = NULL, *sa = cJSON_GetObjectItemCaseSensitive(c, "samples");
    size_t n = 0;
    if (cJSON_IsArray(sa)) {
        /* the record's size limit is 413, not a schema error: count before anything else */
        size_t count = 0;
        for (const cJSON *e = sa->child; e && count <= values_left; e = e->next)
            count++;
        if (count > values_left) {
            char p[API_PTR_MAX];
            api_ptr_key(p, ptr, "samples");
            api_report_add(rep, API_E_TOO_LARGE, p,
                           "the record exceeds %u samples in all channels together",
                           API_MAX_MEAS_VALUES);
            return 0;
        }
    }
    if (api_json_get_array(c, ptr, "samples", API_REQUIRED, values_left, &arr, &n, rep) !=
        API_GOT_OK)
        return 0;
    if (n < 2) {
        api_json_error(rep, ptr, "samples", "must have at least 2 samples");
        return 0;
    }
    ch->samples = core_malloc(n * sizeof *ch->samples);
    if (!ch->samples) {
        api_report_add(rep, CORE_E_NOMEM, ptr, "out of memory");
        return 0;
    }
    size_t i = 0, bad = 0;
    char sp[API_PTR_MAX], p[API_PTR_MAX];
    api_ptr_key(sp, ptr, "samples");
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        if (!cJSON_IsNumber(e) || !(fabs(e->valuedouble) <= API_MAX_SAMPLE_ABS)) {
            if (bad++ < 4) {
                api_ptr_index(p, sp, i);
                api_report_add(rep, API_E_SCHEMA, p,
                               "must be a finite number within +-3.4e38 (stored as float32)");
            }
            ch->samples[i] = 0;
            continue;
        }
        ch->samples[i] = e->valuedouble;
    }
    return bad ? 0 : n;
}

core_code api_meas_parse_item(const cJSON *obj,
                              const char *ptr,
                              const core_unit *u,
                              int with_samples,
                              api_measurement **out,
                              api_report *rep)
{
    *out = NULL;
    if (!cJSON_IsObject(obj))
        return api_json_error(rep, ptr, NULL, "must be a measurement record (an object)");
    size_t n_err0 = rep->n + rep->n_dropped;
    api_measurement *m = core_calloc(1, sizeof *m);
    if (!m)
        return api_report_add(rep, CORE_E_NOMEM, ptr, "out of memory");
    api_json_check_members(obj, ptr, record_members, sizeof record_members / sizeof *record_members,
                           rep);
    const char *s = NULL;
    if (api_json_get_string(obj, ptr, "title", API_REQUIRED, sizeof m->title - 1, &s, rep) ==
        API_GOT_OK) {
        if (!s[0])
            api_json_error(rep, ptr, "title", "must not be empty");
        snprintf(m->title, sizeof m->title, "%s", s);
    }
    s = NULL;
    if (api_json_get_string(obj, ptr, "time", API_OPTIONAL, sizeof m->time - 1, &s, rep) ==
        API_GOT_OK)
        snprintf(m->time, sizeof m->time, "%s", s);
    s = NULL;
    if (api_json_get_string(obj, ptr, "notes", API_OPTIONAL, API_MAX_DESCRIPTION, &s, rep) ==
            API_GOT_OK &&
        !(m->notes = core_malloc(strlen(s) + 1))) {
        api_report_add(rep, CORE_E_NOMEM, ptr, "out of memory");
        goto fail;
    } else if (m->notes) {
        memcpy(m->notes, s, strlen(s) + 1);
    }
    m->speed_rpm = 0;
    api_json_get_number(obj, ptr, "speed_rpm", API_OPTIONAL, API_NONNEG, &m->speed_rpm, rep);
    m->power_mw = opt_num(obj, ptr, "power_mw", API_ANY, rep);
    m->excitation = opt_num(obj, ptr, "excitation", API_NONNEG, rep);
    if (m->excitation > 1.5)
        api_json_error(rep, ptr, "excitation", "must be a fraction of rated excitation, <= 1.5");
    m->sample_rate_hz = NAN;
    api_json_get_number(obj, ptr, "sample_rate_hz", API_REQUIRED, API_POSITIVE, &m->sample_rate_hz,
                        rep);

    const cJSON *arr = NULL;
    size_t n = 0;
    if (api_json_get_array(obj, ptr, "channels", API_REQUIRED, API_MAX_CHANNELS, &arr, &n, rep) ==
        API_GOT_OK) {
        char cp[API_PTR_MAX];
        api_ptr_key(cp, ptr, "channels");
        if (n == 0)
            api_json_error(rep, ptr, "channels", "must have at least one channel");
        m->channels = core_calloc(n ? n : 1, sizeof *m->channels);
        if (!m->channels) {
            api_report_add(rep, CORE_E_NOMEM, ptr, "out of memory");
            goto fail;
        }
        m->n_channels = n;
        size_t i = 0, left = API_MAX_MEAS_VALUES, n_first = 0;
        for (const cJSON *c = arr->child; c; c = c->next, i++) {
            char p[API_PTR_MAX];
            api_ptr_index(p, cp, i);
            size_t got = parse_channel(c, p, u, with_samples, left, &m->channels[i], rep);
            for (size_t j = 0; j < i; j++)
                if (m->channels[i].name[0] && strcmp(m->channels[j].name, m->channels[i].name) == 0)
                    api_json_error(rep, p, "name", "duplicate channel name '%.60s'",
                                   m->channels[i].name);
            if (!with_samples || got == 0)
                continue;
            left -= got;
            if (n_first == 0)
                n_first = got;
            else if (got != n_first)
                api_json_error(rep, p, "samples",
                               "has %zu samples; every channel must have the same count as "
                               "channel 0 (%zu)",
                               got, n_first);
        }
        m->n_samples = n_first;
    }
    if (rep->n + rep->n_dropped != n_err0)
        goto fail;
    *out = m;
    return CORE_OK;
fail:
    api_measurement_destroy(m);
    return rep->code ? rep->code : API_E_SCHEMA;
}

core_code api_measurement_parse(
    const char *json, size_t len, const api_unit *unit, api_measurement **out, api_report *rep)
{
    *out = NULL;
    api_report_init(rep);
    cJSON *doc = api_json_parse(json, len, rep);
    if (!doc)
        return rep->code;
    core_code rc = api_meas_parse_item(doc, "", unit ? api_unit_core(unit) : NULL, 1, out, rep);
    cJSON_Delete(doc);
    return rc;
}

/* ---- CSV -------------------------------------------------------------------------------- */

/* Next line of [*p, end): sets *ls, *le (without CR LF), advances *p. 0 at the end. */
static int next_line(const char **p, const char *end, const char **ls, const char **le)
{
    if (*p >= end)
        return 0;
    const char *s = *p, *e = memchr(s, '\n', (size_t)(end - s));
    *p = e ? e + 1 : end;
    if (!e)
        e = end;
    if (e > s && e[-1] == '\r')
        e--;
    *ls = s;
    *le = e;
    return 1;
}

static int blank(const char *s, const char *e)
{
    for (; s < e; s++)
        if (*s != ' ' && *s != '\t')
            return 0;
    return 1;
}

/* Merge src's members into dst (src wins). */
static int merge_into(cJSON *dst, const cJSON *src)
{
    for (const cJSON *m = src ? src->child : NULL; m; m = m->next) {
        cJSON *d = cJSON_Duplicate(m, 1);
        if (!d)
            return -1;
        if (cJSON_HasObjectItem(dst, m->string))
            cJSON_ReplaceItemInObjectCaseSensitive(dst, m->string, d);
        else
            cJSON_AddItemToObject(dst, m->string, d);
    }
    return 0;
}

/* The metadata: a first line '# {json}' (then the next line is the header: *ls, *le), merged
 * with meta_json's members (those win), into *meta (and *extra, the parsed meta_json; both
 * the caller's to free); each member it lacks of title, sample_rate_hz, channels is an error
 * saying where it can come from. */
static core_code read_meta(const char **p,
                           const char *end,
                           const char **ls,
                           const char **le,
                           const char *meta_json,
                           size_t meta_len,
                           cJSON **meta,
                           cJSON **extra,
                           api_report *rep)
{
    core_code rc = CORE_OK;
    if (**ls == '#') {
        const char *j = *ls + 1;
        char where[API_PTR_MAX];
        if (api_json_find_nul(j, (size_t)(*le - j), where, sizeof where)) {
            return api_report_add(rep, API_E_SCHEMA, where,
                                  "must not contain U+0000 (\\u0000): it would cut the text short");
        }
        *meta = cJSON_ParseWithLengthOpts(j, (size_t)(*le - j), NULL, 0);
        if (!cJSON_IsObject(*meta)) {
            return api_report_add(rep, API_E_SYNTAX, "",
                                  "the first line must be '# ' followed by the metadata as a JSON "
                                  "object");
        }
        if (!next_line(p, end, ls, le))
            return api_report_add(rep, API_E_SYNTAX, "", "the CSV has no header row");
    } else {
        *meta = cJSON_CreateObject();
        if (!*meta)
            return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    }
    if (meta_json && meta_len) {
        *extra = cJSON_ParseWithLengthOpts(meta_json, meta_len, NULL, 0);
        if (!cJSON_IsObject(*extra) || merge_into(*meta, *extra) != 0)
            return api_report_add(rep, API_E_SYNTAX, "", "bad metadata parameters");
    }
    /* a plain logger CSV carries no metadata: say where each missing member can come from */
    static const char *const needed[] = {"title", "sample_rate_hz", "channels"};
    for (size_t i = 0; i < 3; i++)
        if (!cJSON_HasObjectItem(*meta, needed[i]))
            rc = api_json_error(rep, "", needed[i],
                                "is required: give it in the \"meta\" JSON part of a "
                                "multipart/form-data upload beside the CSV part \"data\"%s, or "
                                "in a first CSV line '# {json}'",
                                i < 2 ? " (or as a query parameter)" : "");
    return rc;
}

/* The header row [ls, le): col_of[c] is CSV column c's channel of m, (size_t)-2 for a leading
 * time column, (size_t)-1 for an unknown name; unknown, repeated and missing channels are
 * errors in rep. */
static void map_columns(const char *ls,
                        const char *le,
                        size_t n_cols,
                        const api_measurement *m,
                        size_t *col_of,
                        api_report *rep)
{
    size_t found = 0;
    const char *q = ls;
    for (size_t c = 0; c < n_cols; c++) {
        const char *ce = memchr(q, ',', (size_t)(le - q));
        if (!ce)
            ce = le;
        while (q < ce && (*q == ' ' || *q == '"'))
            q++;
        const char *te = ce;
        while (te > q && (te[-1] == ' ' || te[-1] == '"'))
            te--;
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(te - q < 63 ? te - q : 63), q);
        /* the ' that api_buf_csv puts before a name starting with = + - @ (api/buf.h, OWASP
         * CSV injection) comes off again, so an exported record reads back */
        if (name[0] == '\'' && name[1] && strchr("=+-@\t\r", name[1]))
            memmove(name, name + 1, strlen(name));
        size_t k = api_meas_channel_index(m, name);
        if (k == (size_t)-1 && c == 0 && (strcmp(name, "t_s") == 0 || strcmp(name, "time") == 0)) {
            col_of[c] = (size_t)-2;
        } else if (k == (size_t)-1) {
            api_report_add(rep, API_E_SCHEMA, "/channels",
                           "CSV column %zu '%.60s' is not described in \"channels\"", c + 1, name);
            col_of[c] = (size_t)-1;
        } else {
            for (size_t j = 0; j < c; j++)
                if (col_of[j] == k)
                    api_report_add(rep, API_E_SCHEMA, "/channels",
                                   "CSV column '%.60s' appears twice", name);
            col_of[c] = k;
            found++;
        }
        q = ce + 1;
    }
    for (size_t k = 0; k < m->n_channels && found < m->n_channels; k++) {
        size_t c = 0;
        while (c < n_cols && col_of[c] != k)
            c++;
        if (c == n_cols) {
            char cp[API_PTR_MAX];
            api_ptr_index(cp, "/channels", k);
            api_report_add(rep, API_E_SCHEMA, cp, "channel '%.60s' has no CSV column",
                           m->channels[k].name);
        }
    }
}

/* Data row number `row` [ls, le) into m's samples (col_of: map_columns); a cell that is not
 * a finite number within API_MAX_SAMPLE_ABS, or a row with extra columns, is an error. */
static void parse_row(const char *ls,
                      const char *le,
                      size_t n_cols,
                      const size_t *col_of,
                      size_t row,
                      api_measurement *m,
                      api_report *rep)
{
    const char *q = ls;
    for (size_t c = 0; c < n_cols; c++) {
        const char *ce = q < le ? memchr(q, ',', (size_t)(le - q)) : NULL;
        if (!ce)
            ce = le;
        char num[64], *np = NULL;
        size_t w = (size_t)(ce - q);
        int ok = q <= le && w > 0 && w < sizeof num && (c + 1 < n_cols ? ce < le : 1);
        double v = NAN;
        if (ok) {
            memcpy(num, q, w);
            num[w] = '\0';
            v = strtod(num, &np);
            while (np && (*np == ' ' || *np == '\t'))
                np++;
            ok = np != num && np && *np == '\0' && fabs(v) <= API_MAX_SAMPLE_ABS;
        }
        if (col_of[c] != (size_t)-2) {
            if (!ok) {
                char pp[API_PTR_MAX];
                snprintf(pp, sizeof pp, "/channels/%zu/samples/%zu", col_of[c], row);
                api_report_add(rep, API_E_SCHEMA, pp,
                               "data row %zu, column %zu: must be a finite number within "
                               "+-3.4e38 (stored as float32)",
                               row + 1, c + 1);
            } else {
                m->channels[col_of[c]].samples[row] = v;
            }
        }
        q = ce + 1;
    }
    if (q <= le) {
        char pp[API_PTR_MAX];
        snprintf(pp, sizeof pp, "/channels/0/samples/%zu", row);
        api_report_add(rep, API_E_SCHEMA, pp, "data row %zu has more than %zu columns", row + 1,
                       n_cols);
    }
}

core_code api_measurement_parse_csv(const char *csv,
                                    size_t len,
                                    const char *meta_json,
                                    size_t meta_len,
                                    const api_unit *unit,
                                    api_measurement **out,
                                    api_report *rep)
{
    *out = NULL;
    api_report_init(rep);
    core_code rc = CORE_OK;
    cJSON *meta = NULL, *extra = NULL;
    api_measurement *m = NULL;
    size_t *col_of = NULL; /* CSV column -> channel index */
    const char *p = csv, *end = csv + len, *ls = NULL, *le = NULL;
    if (len > API_MAX_MEAS_CSV_BYTES)
        return api_report_add(rep, API_E_TOO_LARGE, "", "the CSV is larger than %u bytes",
                              API_MAX_MEAS_CSV_BYTES);
    while (next_line(&p, end, &ls, &le) && blank(ls, le))
        ;
    if (!ls || ls >= end || blank(ls, le))
        return api_report_add(rep, API_E_SYNTAX, "", "the CSV is empty: a header row is required");
    rc = read_meta(&p, end, &ls, &le, meta_json, meta_len, &meta, &extra, rep);
    if (rc != CORE_OK)
        goto out;
    rc = api_meas_parse_item(meta, "", unit ? api_unit_core(unit) : NULL, 0, &m, rep);
    if (rc != CORE_OK)
        goto out;

    /* header: channel names (a leading t_s / time column is allowed and ignored) */
    size_t n_cols = 1;
    for (const char *q = ls; q < le; q++)
        n_cols += *q == ',';
    if (n_cols > API_MAX_CHANNELS + 1) {
        rc = api_report_add(rep, API_E_SCHEMA, "/channels", "more than %d columns",
                            API_MAX_CHANNELS + 1);
        goto out;
    }
    col_of = core_malloc(n_cols * sizeof *col_of);
    if (!col_of) {
        rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        goto out;
    }
    map_columns(ls, le, n_cols, m, col_of, rep);
    if (rep->n) {
        rc = rep->code;
        goto out;
    }
    /* rows: count first so each channel is one allocation */
    size_t n_rows = 0;
    const char *save = p;
    while (next_line(&p, end, &ls, &le))
        n_rows += !blank(ls, le);
    if (n_rows < 2) {
        rc = api_report_add(rep, API_E_SCHEMA, "/channels/0/samples",
                            "must have at least 2 samples (data rows)");
        goto out;
    }
    if (n_rows > API_MAX_MEAS_VALUES / m->n_channels) {
        rc = api_report_add(rep, API_E_TOO_LARGE, "/channels",
                            "the record exceeds %u samples in all channels together",
                            API_MAX_MEAS_VALUES);
        goto out;
    }
    for (size_t k = 0; k < m->n_channels; k++)
        if (!(m->channels[k].samples = core_malloc(n_rows * sizeof(double)))) {
            rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
            goto out;
        }
    m->n_samples = n_rows;
    p = save;
    size_t row = 0;
    while (next_line(&p, end, &ls, &le) && rep->n < 8) {
        if (blank(ls, le))
            continue;
        parse_row(ls, le, n_cols, col_of, row, m, rep);
        row++;
    }
    if (rep->n) {
        rc = rep->code;
        goto out;
    }
    *out = m;
    m = NULL;
out:
    core_free(col_of);
    api_measurement_destroy(m);
    cJSON_Delete(extra);
    cJSON_Delete(meta);
    return rc;
}

/* ---- output ----------------------------------------------------------------------------- */

static int add_num_opt(cJSON *o, const char *key, double v)
{
    return isfinite(v) ? cJSON_AddNumberToObject(o, key, v) != NULL : 1;
}

/* The metadata object (no samples); NULL on OOM. */
static cJSON *meta_obj(const api_measurement *m)
{
    cJSON *o = cJSON_CreateObject(), *chs;
    if (!o)
        return NULL;
    int ok = cJSON_AddStringToObject(o, "title", m->title) != NULL;
    if (m->time[0])
        ok &= cJSON_AddStringToObject(o, "time", m->time) != NULL;
    ok &= cJSON_AddNumberToObject(o, "speed_rpm", m->speed_rpm) != NULL;
    ok &= add_num_opt(o, "power_mw", m->power_mw);
    ok &= add_num_opt(o, "excitation", m->excitation);
    if (m->notes)
        ok &= cJSON_AddStringToObject(o, "notes", m->notes) != NULL;
    ok &= cJSON_AddNumberToObject(o, "sample_rate_hz", m->sample_rate_hz) != NULL;
    ok &= cJSON_AddNumberToObject(o, "n_samples", (double)m->n_samples) != NULL;
    ok &= (chs = cJSON_AddArrayToObject(o, "channels")) != NULL;
    for (size_t i = 0; ok && i < m->n_channels; i++) {
        const api_channel *c = &m->channels[i];
        cJSON *co = cJSON_CreateObject();
        ok &= co && cJSON_AddItemToArray(chs, co);
        if (!ok)
            break;
        ok &= cJSON_AddStringToObject(co, "name", c->name) != NULL;
        ok &= cJSON_AddStringToObject(co, "kind", api_channel_kind_name(c->kind)) != NULL;
        if (c->bearing[0])
            ok &= cJSON_AddStringToObject(co, "bearing", c->bearing) != NULL;
        ok &= add_num_opt(co, "angle_deg", c->angle_deg);
        if (c->inclination_deg != 0)
            ok &= add_num_opt(co, "inclination_deg", c->inclination_deg);
        ok &= add_num_opt(co, "E", c->e);
        ok &= add_num_opt(co, "area", c->area);
        ok &= add_num_opt(co, "k", c->k);
    }
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

/* cJSON text -> core_malloc copy (api_free frees core memory); o consumed. */
static core_code take_json(cJSON *o, char **json, core_err *err)
{
    return api_json_print_take(o, json, "measurement", err);
}

core_code api_measurement_meta_json(const api_measurement *m, char **json, core_err *err)
{
    *json = NULL;
    return take_json(meta_obj(m), json, err);
}

core_code
api_measurement_from_meta(const char *meta_json, size_t len, api_measurement **out, core_err *err)
{
    *out = NULL;
    cJSON *doc = cJSON_ParseWithLengthOpts(meta_json, len, NULL, 0);
    api_report rep;
    api_report_init(&rep);
    if (!doc)
        return core_err_set(err, CORE_E_INVALID, "measurement", "stored metadata is not JSON");
    const cJSON *ns = cJSON_GetObjectItemCaseSensitive(doc, "n_samples");
    double n = cJSON_IsNumber(ns) ? ns->valuedouble : NAN;
    api_measurement *m = NULL;
    core_code rc = api_meas_parse_item(doc, "", NULL, 0, &m, &rep);
    cJSON_Delete(doc);
    if (rc != CORE_OK || !(n >= 2 && n <= API_MAX_MEAS_VALUES)) {
        api_measurement_destroy(m);
        return core_err_set(err, rc == CORE_E_NOMEM ? CORE_E_NOMEM : CORE_E_INVALID, "measurement",
                            "stored metadata is not a measurement record");
    }
    m->n_samples = (size_t)n;
    for (size_t i = 0; i < m->n_channels; i++)
        if (!(m->channels[i].samples = core_calloc(m->n_samples, sizeof(double)))) {
            api_measurement_destroy(m);
            return core_err_set(err, CORE_E_NOMEM, "measurement", "out of memory");
        }
    *out = m;
    return CORE_OK;
}

char *api_measurement_csv_head(const api_measurement *m, core_err *err)
{
    char *meta = NULL, *out = NULL;
    if (api_measurement_meta_json(m, &meta, err) != CORE_OK)
        return NULL;
    api_buf b;
    api_buf_init(&b, strlen(meta) + 64u + (size_t)m->n_channels * 160u);
    api_buf_puts(&b, "# ");
    api_buf_puts(&b, meta);
    api_buf_puts(&b, "\nt_s");
    core_free(meta);
    for (size_t k = 0; k < m->n_channels; k++) {
        api_buf_puts(&b, ",");
        api_buf_csv(&b, m->channels[k].name);
    }
    api_buf_puts(&b, "\n");
    api_buf_take(&b, &out, "csv", err);
    return out;
}

size_t api_measurement_csv_rows(const api_measurement *m, size_t *row, char *out, size_t cap)
{
    /* a row is at most 25 bytes per value (%.17g of a double, a comma) plus its newline */
    size_t row_max = ((size_t)m->n_channels + 1) * 25u + 1u, n = 0;
    api_buf b;
    api_buf_init(&b, cap);
    for (; *row < m->n_samples && b.len + row_max <= cap && b.code == CORE_OK; (*row)++) {
        api_buf_exact(&b, (double)*row / m->sample_rate_hz);
        for (size_t k = 0; k < m->n_channels; k++) {
            double v = m->channels[k].samples[*row];
            api_buf_puts(&b, ",");
            if (isfinite(v)) /* a sample stored before non-float32 values were refused */
                api_buf_exact(&b, v);
        }
        api_buf_puts(&b, "\n");
    }
    if (b.code == CORE_OK && b.data) {
        memcpy(out, b.data, b.len);
        n = b.len;
    }
    api_buf_fini(&b);
    return n;
}

core_code api_measurement_csv(const api_measurement *m, char **csv, core_err *err)
{
    *csv = NULL;
    char *head = api_measurement_csv_head(m, err);
    if (!head)
        return err && err->code ? err->code : CORE_E_NOMEM;
    api_buf b;
    /* raw data may be larger than a rendered document: ~25 bytes per value */
    api_buf_init(&b, (size_t)API_MAX_MEAS_VALUES * 26u + 65536u);
    api_buf_puts(&b, head);
    api_free(head);
    char piece[1 << 16];
    size_t row = 0, got;
    while ((got = api_measurement_csv_rows(m, &row, piece, sizeof piece)) > 0)
        api_buf_append(&b, piece, got);
    if (row < m->n_samples && b.code == CORE_OK)
        b.code = CORE_E_NOMEM; /* a row the piece could not take */
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_measurement_preview_json(const api_measurement *m,
                                       size_t max_points,
                                       char **json,
                                       core_err *err)
{
    *json = NULL;
    if (max_points < 2)
        max_points = 2;
    size_t step = (m->n_samples + max_points - 1) / max_points;
    if (step < 1)
        step = 1;
    cJSON *o = meta_obj(m), *pv = NULL, *chs = NULL, *t = NULL;
    int ok = o && (pv = cJSON_AddObjectToObject(o, "preview")) &&
             cJSON_AddNumberToObject(pv, "step", (double)step) &&
             (t = cJSON_AddArrayToObject(pv, "t_s")) &&
             (chs = cJSON_AddArrayToObject(pv, "channels"));
    for (size_t i = 0; ok && i < m->n_samples; i += step) {
        cJSON *v = cJSON_CreateNumber((double)i / m->sample_rate_hz);
        ok &= v && cJSON_AddItemToArray(t, v);
    }
    for (size_t k = 0; ok && k < m->n_channels; k++) {
        const double *x = m->channels[k].samples;
        double lo = x[0], hi = x[0], sum = 0;
        for (size_t i = 0; i < m->n_samples; i++) {
            lo = x[i] < lo ? x[i] : lo;
            hi = x[i] > hi ? x[i] : hi;
            sum += x[i];
        }
        cJSON *co = cJSON_CreateObject(), *s = NULL;
        ok &= co && cJSON_AddItemToArray(chs, co);
        ok &= ok && cJSON_AddStringToObject(co, "name", m->channels[k].name) &&
              cJSON_AddNumberToObject(co, "min", lo) && cJSON_AddNumberToObject(co, "max", hi) &&
              cJSON_AddNumberToObject(co, "mean", sum / (double)m->n_samples) &&
              (s = cJSON_AddArrayToObject(co, "samples"));
        for (size_t i = 0; ok && i < m->n_samples; i += step) {
            cJSON *v = cJSON_CreateNumber(x[i]);
            ok &= v && cJSON_AddItemToArray(s, v);
        }
    }
    if (!ok) {
        cJSON_Delete(o);
        return core_err_set(err, CORE_E_NOMEM, "measurement", "out of memory");
    }
    return take_json(o, json, err);
}
