/* tests/api/test_measurement.c — measurement records (api/measurement.c): validation with JSON
 * Pointers, CSV upload format, stored metadata, raw CSV round trip, preview, size limits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/measurement.h"
#include "api/unit.h"
#include "core/mem.h"
#include "tests/t.h"

static const char unit_json[] =
    "{\"name\":\"u\",\"materials\":{\"s\":{\"E\":2.06e11,\"nu\":0.29,\"rho\":7850}},\"shaft\":{"
    "\"sections\":[{\"length\":4.0,\"outer_diameter\":0.6,\"material\":\"s\",\"elements\":2}]},"
    "\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[1e9,0],[0,1e9]],\"c\":[[0,0],[0,0]]},"
    "{\"name\":\"lower\",\"z\":4,\"k\":[[1e9,0],[0,1e9]],\"c\":[[0,0],[0,0]]}]}";

static api_unit *unit(void)
{
    api_unit *u = NULL;
    api_report rep;
    T_CHECK_EQ(api_unit_parse(unit_json, strlen(unit_json), &u, &rep), CORE_OK);
    return u;
}

static const char good[] =
    "{\"title\":\"Porsi 10 MW\",\"time\":\"2008-03-04T10:00:00Z\",\"speed_rpm\":125,"
    "\"power_mw\":10.2,\"excitation\":0.85,\"notes\":\"upper bracket\",\"sample_rate_hz\":"
    "512.5,\"channels\":[{\"name\":\"s1\",\"kind\":\"spoke_strain\",\"bearing\":\"upper\","
    "\"angle_deg\":15,\"inclination_deg\":5,\"E\":2.06e11,\"area\":0.04262,\"samples\":"
    "[1.25e-6,-2.5e-6,3.75e-6]},{\"name\":\"k1\",\"kind\":\"load_cell\",\"bearing\":\"lower\","
    "\"angle_deg\":90,\"k\":3.3e9,\"samples\":[1,2,3]},{\"name\":\"kp\",\"kind\":\"keyphasor\","
    "\"samples\":[0,5,0]}]}";

T_TEST(measurement_parse_fields)
{
    api_unit *u = unit();
    api_measurement *m = NULL;
    api_report rep;
    T_CHECK_EQ(api_measurement_parse(good, strlen(good), u, &m, &rep), CORE_OK);
    T_CHECK(m != NULL);
    if (m) {
        T_CHECK_STR(m->title, "Porsi 10 MW");
        T_CHECK_STR(m->time, "2008-03-04T10:00:00Z");
        T_CHECK_STR(m->notes, "upper bracket");
        T_CHECK_REL(m->speed_rpm, 125, 0);
        T_CHECK_REL(m->power_mw, 10.2, 0);
        T_CHECK_REL(m->excitation, 0.85, 0);
        T_CHECK_REL(m->sample_rate_hz, 512.5, 0);
        T_CHECK_EQ(m->n_channels, 3);
        T_CHECK_EQ(m->n_samples, 3);
        T_CHECK_EQ(m->channels[0].kind, API_CH_SPOKE_STRAIN);
        T_CHECK_REL(m->channels[0].inclination_deg, 5, 0);
        T_CHECK_REL(m->channels[0].area, 0.04262, 0);
        T_CHECK_REL(m->channels[0].samples[1], -2.5e-6, 0);
        T_CHECK_EQ(m->channels[1].kind, API_CH_LOAD_CELL);
        T_CHECK_REL(m->channels[1].k, 3.3e9, 0);
        T_CHECK_EQ(m->channels[2].kind, API_CH_KEYPHASOR);
        T_CHECK(isnan(m->channels[2].angle_deg));
    }
    /* stored metadata -> record with zeroed samples of the same shape */
    char *meta = NULL;
    core_err e;
    api_measurement *b = NULL;
    T_CHECK_EQ(api_measurement_meta_json(m, &meta, &e), CORE_OK);
    T_CHECK(meta && strstr(meta, "\"samples\"") == NULL && strstr(meta, "\"n_samples\":3"));
    T_CHECK_EQ(api_measurement_from_meta(meta, strlen(meta), &b, &e), CORE_OK);
    if (b) {
        T_CHECK_EQ(b->n_samples, 3);
        T_CHECK_EQ(b->n_channels, 3);
        T_CHECK_STR(b->channels[1].bearing, "lower");
        T_CHECK_REL(b->channels[0].inclination_deg, 5, 0);
        T_CHECK_REL(b->channels[0].samples[2], 0, 0);
    }
    api_measurement_destroy(b);
    b = NULL;
    T_CHECK(api_measurement_from_meta("{\"title\":1}", 11, &b, &e) != CORE_OK);
    T_CHECK(api_measurement_from_meta("nope", 4, &b, &e) != CORE_OK);
    api_free(meta);
    api_measurement_destroy(b);
    api_measurement_destroy(m);
    api_unit_destroy(u);
}

/* The document with one substitution must fail with an error at pointer. */
static void bad(const char *from, const char *to, const char *pointer, core_code code)
{
    char doc[2048];
    const char *p = strstr(good, from);
    T_CHECK(p != NULL);
    if (!p)
        return;
    snprintf(doc, sizeof doc, "%.*s%s%s", (int)(p - good), good, to, p + strlen(from));
    api_unit *u = unit();
    api_measurement *m = NULL;
    api_report rep;
    T_CHECK_EQ(api_measurement_parse(doc, strlen(doc), u, &m, &rep), code);
    T_CHECK(m == NULL);
    int found = 0;
    for (size_t i = 0; i < rep.n; i++)
        found |= strcmp(rep.errors[i].where, pointer) == 0;
    if (!found)
        printf("  %s -> %s: want %s, got %s (%s)\n", from, to, pointer,
               rep.n ? rep.errors[0].where : "-", rep.n ? rep.errors[0].detail : "-");
    T_CHECK(found);
    api_unit_destroy(u);
}

T_TEST(measurement_validation_pointers)
{
    bad("\"title\":\"Porsi 10 MW\",", "", "/title", API_E_SCHEMA);
    bad("\"Porsi 10 MW\"", "\"\"", "/title", API_E_SCHEMA);
    bad("512.5", "0", "/sample_rate_hz", API_E_SCHEMA);
    bad("512.5", "-3", "/sample_rate_hz", API_E_SCHEMA);
    bad("\"speed_rpm\":125", "\"speed_rpm\":-1", "/speed_rpm", API_E_SCHEMA);
    bad("0.85", "7", "/excitation", API_E_SCHEMA);
    bad("\"notes\"", "\"nites\"", "/nites", API_E_SCHEMA);
    bad("\"spoke_strain\"", "\"spoke\"", "/channels/0/kind", API_E_SCHEMA);
    bad("\"bearing\":\"upper\"", "\"bearing\":\"middle\"", "/channels/0/bearing", API_E_SCHEMA);
    bad("\"bearing\":\"upper\",", "", "/channels/0/bearing", API_E_SCHEMA);
    bad("\"angle_deg\":15,", "", "/channels/0/angle_deg", API_E_SCHEMA);
    bad("\"inclination_deg\":5", "\"inclination_deg\":95", "/channels/0/inclination_deg",
        API_E_SCHEMA);
    bad("\"E\":2.06e11,", "", "/channels/0/E", API_E_SCHEMA);
    bad("\"area\":0.04262", "\"area\":0", "/channels/0/area", API_E_SCHEMA);
    bad("\"k\":3.3e9", "\"k\":-1", "/channels/1/k", API_E_SCHEMA);
    bad("-2.5e-6", "\"x\"", "/channels/0/samples/1", API_E_SCHEMA);
    bad("-2.5e-6", "null", "/channels/0/samples/1", API_E_SCHEMA);
    bad("[1,2,3]", "[1,2]", "/channels/1/samples", API_E_SCHEMA);
    bad("[0,5,0]", "[0]", "/channels/2/samples", API_E_SCHEMA);
    bad("\"name\":\"k1\"", "\"name\":\"s1\"", "/channels/1/name", API_E_SCHEMA);
    bad("\"name\":\"k1\"", "\"name\":\"k,1\"", "/channels/1/name", API_E_SCHEMA);
    /* a name the CSV export could not read back (its reader trims header cells; fuzz_meas) */
    bad("\"name\":\"k1\"", "\"name\":\"k1 \"", "/channels/1/name", API_E_SCHEMA);
    bad("\"name\":\"k1\"", "\"name\":\"\\tk1\"", "/channels/1/name", API_E_SCHEMA);
    bad("\"kind\":\"keyphasor\",", "\"kind\":\"keyphasor\",\"gain\":2,", "/channels/2/gain",
        API_E_SCHEMA);
    bad("{\"name\":\"kp\"", "7,{\"name\":\"kp\"", "/channels/2", API_E_SCHEMA);
    bad("\"channels\":[", "\"channels\":[],\"x\":[", "/channels", API_E_SCHEMA);
    bad("}]}", "}]", "", API_E_SYNTAX);

    /* more than API_MAX_CHANNELS channels */
    size_t cap = 200000, len = 0;
    char *doc = malloc(cap);
    len += (size_t)snprintf(doc + len, cap - len,
                            "{\"title\":\"t\",\"sample_rate_hz\":10,\"channels\":[");
    for (int i = 0; i < API_MAX_CHANNELS + 1; i++)
        len += (size_t)snprintf(doc + len, cap - len,
                                "%s{\"name\":\"c%d\",\"kind\":\"keyphasor\",\"samples\":[0,1]}",
                                i ? "," : "", i);
    len += (size_t)snprintf(doc + len, cap - len, "]}");
    api_measurement *m = NULL;
    api_report rep;
    T_CHECK_EQ(api_measurement_parse(doc, len, NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.errors[0].where, "/channels");
    free(doc);

    /* a body over API_MAX_BODY_BYTES is refused unread (413), JSON and CSV alike */
    size_t big = 9u << 20;
    char *huge = malloc(big);
    memset(huge, ' ', big);
    huge[0] = '{';
    huge[big - 1] = '}';
    T_CHECK_EQ(api_measurement_parse(huge, big, NULL, &m, &rep), API_E_TOO_LARGE);
    /* CSV may be larger (no tree is built) up to API_MAX_MEAS_CSV_BYTES; beyond, it is
     * refused from the length alone before a byte is read (so a short buffer suffices) */
    T_CHECK_EQ(api_measurement_parse_csv(huge, (size_t)API_MAX_MEAS_CSV_BYTES + 1, NULL, 0, NULL,
                                         &m, &rep),
               API_E_TOO_LARGE);
    T_CHECK_EQ(api_measurement_parse_csv(huge, big, NULL, 0, NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK(m == NULL);
    free(huge);
}

static const char csv_meta[] =
    "# {\"title\":\"csv upload\",\"speed_rpm\":83.3,\"channels\":[{\"name\":\"g0\",\"kind\":"
    "\"spoke_strain\",\"bearing\":\"lower\",\"angle_deg\":0,\"E\":2.06e11,\"area\":0.0273},"
    "{\"name\":\"d x\",\"kind\":\"displacement\",\"bearing\":\"lower\",\"angle_deg\":0}]}\n";

T_TEST(measurement_csv_upload_and_round_trip)
{
    api_unit *u = unit();
    char csv[2048];
    snprintf(csv, sizeof csv,
             "%st_s,d x,g0\r\n0,1.5e-5,2.385e-6\r\n0.002,  -1.25e-5 ,3e-6\r\n\r\n0.004,7e-6,"
             "-4.125e-6\r\n",
             csv_meta);
    api_measurement *m = NULL, *b = NULL;
    api_report rep;
    const char q[] = "{\"sample_rate_hz\":500,\"title\":\"from the query\"}";
    T_CHECK_EQ(api_measurement_parse_csv(csv, strlen(csv), q, strlen(q), u, &m, &rep), CORE_OK);
    T_CHECK(m != NULL);
    if (!m) {
        api_unit_destroy(u);
        return;
    }
    T_CHECK_STR(m->title, "from the query"); /* query parameters win */
    T_CHECK_REL(m->sample_rate_hz, 500, 0);
    T_CHECK_REL(m->speed_rpm, 83.3, 0);
    T_CHECK_EQ(m->n_samples, 3);                         /* the blank line is skipped */
    T_CHECK_REL(m->channels[0].samples[0], 2.385e-6, 0); /* g0: columns follow the header */
    T_CHECK_REL(m->channels[1].samples[1], -1.25e-5, 0);
    T_CHECK_REL(m->channels[0].samples[2], -4.125e-6, 0);

    /* raw CSV out reads back to the same doubles */
    char *out = NULL;
    core_err e;
    T_CHECK_EQ(api_measurement_csv(m, &out, &e), CORE_OK);
    T_CHECK(out && strncmp(out, "# {\"title\":\"from the query\"", 27) == 0);
    T_CHECK(out && strstr(out, "\nt_s,g0,d x\n0,2.385e-06,1.5e-05\n"));
    T_CHECK_EQ(api_measurement_parse_csv(out, strlen(out), NULL, 0, u, &b, &rep), CORE_OK);
    if (b) {
        T_CHECK_EQ(b->n_samples, 3);
        T_CHECK_REL(b->sample_rate_hz, 500, 0);
        for (size_t k = 0; k < 2; k++)
            for (size_t i = 0; i < 3; i++)
                T_CHECK_REL(b->channels[k].samples[i], m->channels[k].samples[i], 0);
    }
    api_free(out);
    api_measurement_destroy(b);

    /* preview: every k-th sample, k = ceil(3 / 2) = 2 */
    char *pv = NULL;
    T_CHECK_EQ(api_measurement_preview_json(m, 2, &pv, &e), CORE_OK);
    T_CHECK(pv && strstr(pv, "\"step\":2") && strstr(pv, "\"t_s\":[0,0.004]"));
    T_CHECK(pv && strstr(pv, "\"min\":-4.125e-06") != NULL);
    api_free(pv);
    api_measurement_destroy(m);
    api_unit_destroy(u);
}

static void bad_csv(const char *csv, const char *q, const char *pointer, core_code code)
{
    api_unit *u = unit();
    api_measurement *m = NULL;
    api_report rep;
    T_CHECK_EQ(api_measurement_parse_csv(csv, strlen(csv), q, q ? strlen(q) : 0, u, &m, &rep),
               code);
    T_CHECK(m == NULL);
    int found = 0;
    for (size_t i = 0; i < rep.n; i++)
        found |= strcmp(rep.errors[i].where, pointer) == 0;
    if (!found)
        printf("  want %s, got %s (%s)\n", pointer, rep.n ? rep.errors[0].where : "-",
               rep.n ? rep.errors[0].detail : "-");
    T_CHECK(found);
    api_unit_destroy(u);
}

T_TEST(measurement_csv_errors)
{
    char csv[2048];
    const char fs[] = "{\"sample_rate_hz\":500}";
    bad_csv("", fs, "", API_E_SYNTAX);
    bad_csv("# {not json\ng0\n1\n2\n", fs, "", API_E_SYNTAX);
    snprintf(csv, sizeof csv, "%sg0,d x\n1,2\n3,4\n", csv_meta);
    bad_csv(csv, NULL, "/sample_rate_hz", API_E_SCHEMA);
    bad_csv(csv, "{\"sample_rate_hz\":0}", "/sample_rate_hz", API_E_SCHEMA);
    bad_csv("g0\n1\n2\n", fs, "/channels", API_E_SCHEMA); /* no channel descriptions */
    snprintf(csv, sizeof csv, "%sg0,d x,extra\n1,2,3\n3,4,5\n", csv_meta);
    bad_csv(csv, fs, "/channels", API_E_SCHEMA); /* an undescribed column */
    snprintf(csv, sizeof csv, "%sg0\n1\n3\n", csv_meta);
    bad_csv(csv, fs, "/channels/1", API_E_SCHEMA); /* a described channel without column */
    snprintf(csv, sizeof csv, "%sg0,d x\n1,2\n3,x4\n", csv_meta);
    bad_csv(csv, fs, "/channels/1/samples/1", API_E_SCHEMA);
    snprintf(csv, sizeof csv, "%sg0,d x\n1,2\n3\n", csv_meta);
    bad_csv(csv, fs, "/channels/1/samples/1", API_E_SCHEMA);
    snprintf(csv, sizeof csv, "%sg0,d x\n1,2\n3,4,5\n", csv_meta);
    bad_csv(csv, fs, "/channels/0/samples/1", API_E_SCHEMA);
    snprintf(csv, sizeof csv, "%sg0,d x\n1,nan\n3,4\n", csv_meta);
    bad_csv(csv, fs, "/channels/1/samples/0", API_E_SCHEMA);
    snprintf(csv, sizeof csv, "%sg0,d x\n1,2\n", csv_meta);
    bad_csv(csv, fs, "/channels/0/samples", API_E_SCHEMA); /* one row */
    snprintf(csv, sizeof csv, "%sg0,d x\n", csv_meta);
    bad_csv(csv, fs, "/channels/0/samples", API_E_SCHEMA);
    snprintf(csv, sizeof csv, "%s", csv_meta);
    bad_csv(csv, fs, "", API_E_SYNTAX); /* no header */
}
