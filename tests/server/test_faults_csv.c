/* tests/server/test_faults_csv.c — the values that used to get through (issue 11, "bad values
 * that get through"), at the api layer the server calls: a 100 000-point transient CSV is
 * complete and exact (its scaling is bench/bench_csv.c), cells that a spreadsheet would run
 * as formulas are neutralised, a sweep over +-1e308 exports, samples beyond float32 are
 * refused at their pointer, a transient at 1e308 rpm is a 422 at /speed_rpm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/buf.h"
#include "api/cost.h"
#include "api/job.h"
#include "api/limits.h"
#include "api/measurement.h"
#include "api/plot.h"
#include "api/problem.h"
#include "api/request.h"
#include "api/unit.h"
#include "server/cli.h"
#include "tests/t.h"

enum { N_ROWS = 100000 };

static cJSON *series(cJSON *obj, const char *key, size_t n, double a, double b)
{
    cJSON *arr = cJSON_AddArrayToObject(obj, key);
    for (size_t i = 0; arr && i < n; i++)
        cJSON_AddItemToArray(arr, cJSON_CreateNumber(a * (double)i + b));
    return arr;
}

/* Row i of the transient table is t = i/4, radius = i + 1, contact_force = 2 i, slip = 3,
 * whirl = -i, then x = 5 i, y = 7 i of the one point: every cell an exact short number. */
T_TEST(srv_faults_csv_transient_100k_rows)
{
    cJSON *root = cJSON_CreateObject(), *se = cJSON_AddObjectToObject(root, "series");
    series(se, "t", N_ROWS, 0.25, 0);
    series(se, "radius", N_ROWS, 1, 1);
    series(se, "contact_force", N_ROWS, 2, 0);
    series(se, "slip_speed", N_ROWS, 0, 3);
    series(se, "whirl", N_ROWS, -1, 0);
    cJSON *pts = cJSON_AddArrayToObject(se, "points"), *p = cJSON_CreateObject();
    cJSON_AddStringToObject(p, "name", "runner");
    series(p, "x", N_ROWS, 5, 0);
    series(p, "y", N_ROWS, 7, 0);
    cJSON_AddItemToArray(pts, p);
    char *text = cJSON_PrintUnformatted(root), *csv = NULL;
    cJSON_Delete(root);
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_result_csv("transient", text, strlen(text), &csv, &err), CORE_OK);
    cJSON_free(text);
    if (!csv)
        return;
    size_t rows = 0, bad = 0;
    const char *line = csv, *nl;
    T_CHECK(strncmp(csv,
                    "t_s,radius_m,contact_force_n,slip_speed_m_s,whirl_m2_s,runner x_m,runner "
                    "y_m\r\n",
                    77) == 0);
    line = strchr(csv, '\n') + 1;
    for (; (nl = strchr(line, '\n')) != NULL; line = nl + 1, rows++) {
        double v[7];
        size_t i = rows;
        if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                   &v[6]) != 7 ||
            v[0] != 0.25 * (double)i || v[1] != (double)i + 1 || v[2] != 2.0 * (double)i ||
            v[3] != 3 || v[4] != -(double)i || v[5] != 5.0 * (double)i || v[6] != 7.0 * (double)i)
            bad++;
    }
    T_CHECK_EQ(rows, N_ROWS);
    T_CHECK_EQ(bad, 0);
    api_free(csv);
}

/* OWASP CSV injection: text cells starting with = + - @ get a leading ' inside quotes; plain
 * names and numbers (negative ones too) stay as they are. */
T_TEST(srv_faults_csv_formula_cells_neutralised)
{
    static const char *const in[] = {"=cmd|' /C calc'!A0", "+1+1",  "-2+3",
                                     "@SUM(A1)",           "upper", "a,b"};
    static const char *const want[] = {"\"'=cmd|' /C calc'!A0\"", "\"'+1+1\"", "\"'-2+3\"",
                                       "\"'@SUM(A1)\"",           "upper",     "\"a,b\""};
    for (size_t i = 0; i < 6; i++) {
        api_buf b;
        char *s = NULL;
        api_buf_init(&b, 1024);
        api_buf_csv(&b, in[i]);
        T_CHECK_EQ(api_buf_take(&b, &s, "csv", NULL), CORE_OK);
        T_CHECK_STR(s, want[i]);
        api_free(s);
    }
    /* through a whole export: a spectrum whose channel is named like a formula */
    static const char res[] = "{\"df_hz\":0.5,\"spectra\":[{\"name\":\"=HYPERLINK(1)\",\"amp\":[-1,"
                              "2]},{\"name\":\"ok\",\"amp\":[3,4]}]}";
    char *csv = NULL;
    T_CHECK_EQ(api_result_csv("spectrum", res, strlen(res), &csv, NULL), CORE_OK);
    T_CHECK_STR(csv, "freq_hz,\"'=HYPERLINK(1)\",ok\r\n0,-1,3\r\n0.5,2,4\r\n");
    api_free(csv);
}

/* A sweep over +-1e308: the stored result of such a run (two values null) exports with
 * empty cells instead of a 500. */
T_TEST(srv_faults_csv_sweep_over_huge_range)
{
    static const char res[] =
        "{\"type\":\"sweep\",\"analysis\":\"modal\",\"speed_rpm\":125,\"modes\":2,\"parameters\":[{"
        "\"pointer\":\"/rigid_bodies/0/mass\",\"values\":[null,null,1e+308]}],\"shape\":[3,1],"
        "\"counts\":{\"stable\":1,\"unstable\":0,\"no_stationary_point\":0,\"invalid\":2},"
        "\"points\":[{\"index\":[0],\"values\":[null],\"valid\":false,\"reason\":\"must be a "
        "number\"},{\"index\":[1],\"values\":[null],\"valid\":false,\"reason\":\"must be a "
        "number\"},{\"index\":[2],\"values\":[1e+308],\"valid\":true,\"found\":true,\"stable\":"
        "true,\"max_real\":-1.5,\"min_damping_ratio\":0.03,\"frequencies_hz\":[7.1,7.3]}]}";
    char *csv = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_result_csv("sweep", res, strlen(res), &csv, &err), CORE_OK);
    T_CHECK(csv && strstr(csv, "\n,0,0,0,,,,,must be a number\n"));
    T_CHECK(csv && strstr(csv, "\n1e+308,1,1,1,-1.5,0.03,7.1,,\n"));
    api_free(csv);
}

/* Samples beyond float32 (stored as float32: they would become infinity) are refused with
 * their pointer, in JSON and in CSV; FLT_MAX itself is accepted. */
T_TEST(srv_faults_samples_beyond_float32_refused)
{
    static const char json[] =
        "{\"title\":\"t\",\"sample_rate_hz\":100,\"channels\":[{\"name\":\"a\",\"kind\":"
        "\"keyphasor\",\"samples\":[1,4e38,-3.4028234663852886e38]}]}";
    api_measurement *m = NULL;
    api_report rep;
    T_CHECK_EQ(api_measurement_parse(json, strlen(json), NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK(m == NULL);
    T_CHECK_EQ(rep.n, 1);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/channels/0/samples/1");
    static const char csv[] =
        "# {\"title\":\"t\",\"sample_rate_hz\":100,\"channels\":[{\"name\":\"a\",\"kind\":"
        "\"keyphasor\"}]}\na\n1\n2\n-5e38\n";
    T_CHECK_EQ(api_measurement_parse_csv(csv, strlen(csv), NULL, 0, NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/channels/0/samples/2");
    static const char ok[] =
        "{\"title\":\"t\",\"sample_rate_hz\":100,\"channels\":[{\"name\":\"a\",\"kind\":"
        "\"keyphasor\",\"samples\":[1,3.4028234663852886e38]}]}";
    T_CHECK_EQ(api_measurement_parse(ok, strlen(ok), NULL, &m, &rep), CORE_OK);
    api_measurement_destroy(m);
}

/* speed_rpm 1e308 gave a non-finite system and a 500: now a 422 at the speed, for one speed
 * and for a range's end. */
T_TEST(srv_faults_speed_beyond_limit_refused)
{
    char path[1024], *text = NULL;
    size_t len = 0;
    api_unit *u = NULL;
    api_report rep;
    snprintf(path, sizeof path, "%s/examples/kaplan_45mw.json", t_srcdir());
    T_CHECK_EQ(srv_cli_read_file(path, 1 << 20, &text, &len, NULL), CORE_OK);
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), CORE_OK);
    free(text);
    static const char *const reqs[] = {
        "{\"type\":\"transient\",\"speed_rpm\":1e308,\"revolutions\":3}",
        "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":1e308,\"steps\":3}}"};
    static const char *const where[] = {"/speed_rpm", "/speed_rpm/to"};
    for (size_t i = 0; i < 2 && u; i++) {
        api_request *req = NULL;
        T_CHECK_EQ(api_request_parse(reqs[i], strlen(reqs[i]), u, &req, &rep), API_E_SCHEMA);
        T_CHECK_EQ(api_http_status(rep.code), 422);
        T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, where[i]);
        api_request_destroy(req);
    }
    api_unit_destroy(u);
}

/* The work estimate (api/cost.h) on the 45 MW unit: the example requests are far below the
 * cap; a million-revolution full-model transient and a 101 x 101 sweep of 1001-speed
 * Campbell diagrams are over it, refused at the members that multiply the work. */
T_TEST(srv_faults_cost_estimate)
{
    char path[1024], *text = NULL;
    size_t len = 0;
    api_unit *u = NULL;
    api_report rep;
    double work = 0;
    snprintf(path, sizeof path, "%s/examples/kaplan_45mw.json", t_srcdir());
    T_CHECK_EQ(srv_cli_read_file(path, 1 << 20, &text, &len, NULL), CORE_OK);
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), CORE_OK);
    free(text);
    if (!u)
        return;
    const core_unit *cu = api_unit_core(u);
    static const char *const fine[] = {"kaplan_45mw_bifurcation", "kaplan_45mw_transient",
                                       "kaplan_45mw_campbell", "kaplan_45mw_runup"};
    for (size_t i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/examples/requests/%s.json", t_srcdir(), fine[i]);
        T_CHECK_EQ(srv_cli_read_file(path, 1 << 20, &text, &len, NULL), CORE_OK);
        T_CHECK_EQ(api_request_cost(text, len, cu, &work, &rep), CORE_OK);
        T_CHECK(work > 0 && work < API_MAX_JOB_WORK / 100);
        free(text);
    }
    /* closed form: campbell of 11 speeds = 11 x 10 (2n)^3 with n = 4 x nodes */
    double nodes = 3.0 + (double)cu->n_bodies + (double)cu->n_bearings;
    for (size_t i = 0; i < cu->n_sections; i++)
        nodes += (double)cu->sections[i].elements;
    static const char cb[] =
        "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":1,\"steps\":11}}";
    T_CHECK_EQ(api_request_cost(cb, strlen(cb), cu, &work, &rep), CORE_OK);
    T_CHECK_REL(work, 11 * 10 * pow(8 * nodes, 3), 1e-12);
    static const char tr[] = "{\"type\":\"transient\",\"speed_rpm\":300,\"revolutions\":1e6}";
    T_CHECK_EQ(api_request_cost(tr, strlen(tr), cu, &work, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/revolutions");
    static const char sw[] =
        "{\"type\":\"sweep\",\"parameters\":[{\"pointer\":\"/"
        "a\",\"from\":0,\"to\":1,\"steps\":101},"
        "{\"pointer\":\"/b\",\"from\":0,\"to\":1,\"steps\":101}],\"analysis\":{\"type\":"
        "\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":1,\"steps\":1001}}}";
    T_CHECK_EQ(api_request_cost(sw, strlen(sw), cu, &work, &rep), API_E_SCHEMA);
    T_CHECK_EQ(rep.n, 3);
    T_CHECK_STR(rep.n == 3 ? rep.errors[0].where : NULL, "/parameters/0/steps");
    T_CHECK_STR(rep.n == 3 ? rep.errors[2].where : NULL, "/analysis/speed_rpm/steps");
    api_unit_destroy(u);
}

typedef struct stop_at {
    int calls, stop_on;
    double last;
} stop_at;

static int stop_cb(void *ctx, double fraction)
{
    stop_at *s = ctx;
    s->last = fraction;
    return ++s->calls >= s->stop_on;
}

/* Cancel reaches a measurement analysis between channels: a spectrum of the 22-channel
 * Porsi operating record asked to stop at its third progress call (start, channel 0,
 * channel 1) ends CORE_E_CANCELLED there — before, it ran every channel and only saw the
 * flag at the end (second call). */
T_TEST(srv_faults_measurement_cancel_between_channels)
{
    char path[1024], *unit = NULL, *rec = NULL;
    size_t ulen = 0, rlen = 0;
    snprintf(path, sizeof path, "%s/examples/measurements/porsi_unit.json", t_srcdir());
    T_CHECK_EQ(srv_cli_read_file(path, 1 << 20, &unit, &ulen, NULL), CORE_OK);
    snprintf(path, sizeof path, "%s/examples/measurements/porsi_operating.json", t_srcdir());
    T_CHECK_EQ(srv_cli_read_file(path, 1 << 22, &rec, &rlen, NULL), CORE_OK);
    if (!unit || !rec) {
        free(unit);
        free(rec);
        return;
    }
    char *req = malloc(rlen + 64);
    snprintf(req, rlen + 64, "{\"type\":\"spectrum\",\"measurement\":%s}", rec);
    api_job *job = NULL;
    api_report rep;
    T_CHECK_EQ(api_job_create(unit, ulen, req, strlen(req), &job, &rep, NULL), CORE_OK);
    if (job) {
        stop_at s = {0, 3, -1};
        core_err err;
        core_err_clear(&err);
        T_CHECK_EQ(api_job_run_chunk(job, 0, 1, stop_cb, &s, &err), CORE_E_CANCELLED);
        T_CHECK_EQ(s.calls, 3);
        T_CHECK(s.last > 0 && s.last < 0.1); /* one channel of 22 done */
    }
    api_job_destroy(job);
    free(req);
    free(unit);
    free(rec);
}

/* The raw-data export reads back as an upload although the formula guard changed names:
 * "+x" and "@y" are written "'+x", "'@y" and the header reader takes the ' off again
 * (found by tests/fuzz/fuzz_meas's round trip). Commas and quotes are refused in names. */
T_TEST(srv_faults_csv_names_round_trip)
{
    static const char json[] =
        "{\"title\":\"=t\",\"sample_rate_hz\":10,\"channels\":[{\"name\":\"+x\",\"kind\":"
        "\"keyphasor\",\"samples\":[1,2]},{\"name\":\"@y\",\"kind\":\"keyphasor\",\"samples\":"
        "[3,4]},{\"name\":\"plain\",\"kind\":\"keyphasor\",\"samples\":[5,-6]}]}";
    api_measurement *m = NULL, *b = NULL;
    api_report rep;
    char *csv = NULL;
    T_CHECK_EQ(api_measurement_parse(json, strlen(json), NULL, &m, &rep), CORE_OK);
    if (!m)
        return;
    T_CHECK_EQ(api_measurement_csv(m, &csv, NULL), CORE_OK);
    T_CHECK(csv && strstr(csv, "\nt_s,\"'+x\",\"'@y\",plain\n0,1,3,5\n0.1,2,4,-6\n"));
    T_CHECK_EQ(api_measurement_parse_csv(csv, strlen(csv), NULL, 0, NULL, &b, &rep), CORE_OK);
    for (size_t k = 0; b && k < 3; k++) {
        T_CHECK_STR(b->channels[k].name, m->channels[k].name);
        T_CHECK_REL(b->channels[k].samples[1], m->channels[k].samples[1], 0);
    }
    api_measurement_destroy(b);
    api_measurement_destroy(m);
    api_free(csv);
}

/* U+0000 — the escape or a raw NUL byte — would cut a name short (cJSON keeps it, C stops
 * there): every JSON input refuses it at the string's pointer (api_json_parse), the CSV
 * metadata line too. */
T_TEST(srv_faults_nul_refused_at_pointer)
{
    api_report rep;
    api_measurement *m = NULL;
    static const char rec[] = "{\"title\":\"t\",\"sample_rate_hz\":10,\"channels\":[{\"name\":"
                              "\"k\",\"kind\":\"keyphasor\",\"samples\":[1,2]}]}";
    char buf[256];
    /* the escape in the title, then a raw NUL byte in the channel name */
    static const char esc[] = "{\"title\":\"a\\u0000b\",\"sample_rate_hz\":10,\"channels\":[{"
                              "\"name\":\"k\",\"kind\":\"keyphasor\",\"samples\":[1,2]}]}";
    T_CHECK_EQ(api_measurement_parse(esc, strlen(esc), NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/title");
    size_t n = strlen(rec);
    memcpy(buf, rec, n + 1);
    buf[strstr(buf, "\"k\"") - buf + 1] = '\0'; /* "k" -> "\0" */
    T_CHECK_EQ(api_measurement_parse(buf, n, NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/channels/0/name");
    static const char csv[] = "# {\"title\":\"t\",\"sample_rate_hz\":10,\"channels\":[{\"name\":"
                              "\"k\",\"kind\":\"keyphasor\",\"notes\\u0000\":1}]}\nk\n1\n2\n";
    T_CHECK_EQ(api_measurement_parse_csv(csv, strlen(csv), NULL, 0, NULL, &m, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/channels/0/notes\xEF\xBF\xBF");
    T_CHECK(m == NULL);
    /* a unit name through the unit parser */
    api_unit *u = NULL;
    static const char unit[] = "{\"name\":\"Kap\\u0000lan\"}";
    T_CHECK_EQ(api_unit_parse(unit, strlen(unit), &u, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.n ? rep.errors[0].where : NULL, "/name");
    api_unit_destroy(u);
}
