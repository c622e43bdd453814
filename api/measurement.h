/* api/measurement.h — measurement records (docs/API.md "Measurements"): JSON and CSV in, validated
 * against the unit they belong to, the stored form (metadata JSON + one float array per
 * channel), the raw CSV and the decimated preview out.
 *
 * A record: {"title", "time"?, "speed_rpm", "power_mw"?, "excitation"?, "notes"?,
 * "sample_rate_hz", "channels": [{"name", "kind", "bearing"?, "angle_deg"?,
 * "inclination_deg"?, "E"?, "area"?, "k"?, "samples": [...]}]}. Rules (422 with a JSON
 * Pointer each): title a non-empty string, sample_rate_hz > 0, speed_rpm >= 0, excitation in
 * [0, 1]?, power_mw finite; 1..API_MAX_CHANNELS channels with unique non-empty names, a known
 * kind, a bearing that names a bearing of the unit (required for spoke_strain, load_cell,
 * temperature_strain and displacement), angle_deg required for spoke_strain, load_cell and
 * displacement, E > 0 and area > 0 required for spoke_strain, k > 0 for load_cell; samples
 * finite numbers, at least 2, the same count in every channel. More than API_MAX_MEAS_VALUES
 * samples in all is 413 (API_E_TOO_LARGE, pointer /channels). */
#ifndef API_MEASUREMENT_H
#define API_MEASUREMENT_H

#include <stddef.h>

#include "api/limits.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/err.h"

#define API_MEAS_PREVIEW 500 /* points per channel in a preview */

typedef enum api_channel_kind {
    API_CH_SPOKE_STRAIN = 0,
    API_CH_TEMPERATURE_STRAIN,
    API_CH_LOAD_CELL,
    API_CH_DISPLACEMENT,
    API_CH_SHAFT_AXIAL,
    API_CH_SHAFT_TORSION,
    API_CH_SHAFT_BENDING,
    API_CH_KEYPHASOR
} api_channel_kind;

typedef struct api_channel {
    char name[64];
    api_channel_kind kind;
    char bearing[64];       /* "" when not given */
    double angle_deg;       /* NAN when not given */
    double inclination_deg; /* 0 when not given */
    double e;               /* Young's modulus, Pa; NAN when not given */
    double area;            /* m^2; NAN when not given */
    double k;               /* load cell calibration, N per unit strain; NAN when not given */
    double *samples;        /* n_samples of the record (owned) */
} api_channel;

typedef struct api_measurement {
    char title[256];
    char time[64];         /* "" when not given */
    double speed_rpm;      /* 0 when not given (standstill reference) */
    double power_mw;       /* NAN when not given */
    double excitation;     /* NAN when not given */
    char *notes;           /* NULL when not given (owned) */
    double sample_rate_hz; /* > 0 */
    size_t n_samples;      /* per channel, >= 2 */
    size_t n_channels;
    api_channel *channels; /* owned */
} api_measurement;

/* Name of a channel kind ("spoke_strain", ...), static storage. */
const char *api_channel_kind_name(api_channel_kind kind);

/* Parse and validate a record (JSON text, len bytes) against unit (bearing names; NULL
 * skips that check). CORE_OK: *out is new, caller destroys. Else *out NULL and rep lists the
 * errors (API_E_SYNTAX 400, API_E_SCHEMA 422, API_E_TOO_LARGE 413). */
core_code api_measurement_parse(
    const char *json, size_t len, const api_unit *unit, api_measurement **out, api_report *rep);

/* A record from CSV text: an optional first line "# {metadata JSON}" (the record without
 * "samples"), then a header row of channel names, then one row of numbers per sample.
 * meta_json (may be NULL) is further metadata (the server's multipart "meta" part and query
 * parameters) whose members
 * win over the comment line's. A column whose name has no entry in "channels" is an error
 * (every column must be described). Pointers: metadata members as in JSON; a bad number at
 * /channels/J/samples/I (J the channel's index in "channels", I the data row from 0). */
core_code api_measurement_parse_csv(const char *csv,
                                    size_t len,
                                    const char *meta_json,
                                    size_t meta_len,
                                    const api_unit *unit,
                                    api_measurement **out,
                                    api_report *rep);

void api_measurement_destroy(api_measurement *m); /* NULL is fine */

/* The metadata as stored: the record without samples plus "n_samples" (compact JSON,
 * NUL-terminated). CORE_OK and *json (caller frees with api_free), else CORE_E_NOMEM. */
core_code api_measurement_meta_json(const api_measurement *m, char **json, core_err *err);

/* A record from stored metadata (api_measurement_meta_json's text): channels get zeroed
 * sample arrays of n_samples that the caller fills (the stored float arrays). CORE_OK and
 * *out, else CORE_E_INVALID (not stored metadata), CORE_E_NOMEM. */
core_code
api_measurement_from_meta(const char *meta_json, size_t len, api_measurement **out, core_err *err);

/* Raw data as CSV: "# {metadata}" line, header "t_s,<names>", one row per sample (t = i/fs;
 * values printed so they read back to the same double). CORE_OK and *csv (api_free). */
core_code api_measurement_csv(const api_measurement *m, char **csv, core_err *err);
/* The same text in pieces, for a streamed download (server/handlers_measurements.c): the
 * "# {metadata}" and header lines (api_free; NULL + err on failure), then
 * api_measurement_csv_rows, which writes whole rows from *row on into out (cap >= 64 KiB)
 * and advances *row: the bytes written, 0 once every row is out. A non-finite sample (stored
 * before such values were refused at upload) is an empty cell. */
char *api_measurement_csv_head(const api_measurement *m, core_err *err);
size_t api_measurement_csv_rows(const api_measurement *m, size_t *row, char *out, size_t cap);

/* Metadata plus a decimated preview (JSON text): {"...metadata", "preview": {"t_s": [...],
 * "step": k, "channels": [{"name", "min", "max", "mean", "samples": [...]}]}} with every
 * k-th sample, k = ceil(n / max_points). CORE_OK and *json (api_free). */
core_code api_measurement_preview_json(const api_measurement *m,
                                       size_t max_points,
                                       char **json,
                                       core_err *err);

#endif
