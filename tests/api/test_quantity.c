/* tests/api/test_quantity.c — quantity strings with units (api/quantity.h) and plausibility
 * warnings (api/plausible.h).
 * Expected values are the definitions of the units (1 mm = 1e-3 m, 1 t = 1000 kg,
 * 1 rpm = 2 pi / 60 rad/s, 1 degree = pi / 180 rad), computed here, never read back from
 * the converter. The unit database is loaded the way server/quantities.c does. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/json_check.h"
#include "api/plausible.h"
#include "api/quantity.h"
#include "api/unit.h"
#include "core/mem.h"
#include "core/unit.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

static ut_system *load(void)
{
    ut_set_error_message_handler(ut_ignore);
    ut_system *sys = ut_read_xml(NULL);
    T_CHECK(sys != NULL);
    if (sys)
        T_CHECK_EQ(api_quantity_system_extend(sys), CORE_OK);
    return sys;
}

/* text at pointer ptr of a document of kind, converted; NAN when refused. */
static double conv(ut_system *sys, api_doc kind, const char *ptr, const char *text)
{
    const api_dim *dim = api_quantity_field(kind, ptr);
    double v = NAN;
    char msg[256];
    if (!dim)
        return NAN;
    if (api_quantity_convert(sys, dim, text, &v, msg, sizeof msg) != CORE_OK)
        return NAN;
    return v;
}

T_TEST(quantity_conversions)
{
    ut_system *sys = load();
    if (!sys)
        return;
    const api_doc U = API_DOC_UNIT, R = API_DOC_REQUEST, M = API_DOC_MEASUREMENT;
    T_CHECK_REL(conv(sys, U, "/shaft/sections/0/outer_diameter", "1000 mm"), 1.0, 1e-12);
    T_CHECK_REL(conv(sys, U, "/shaft/sections/3/length", "-2.5e-3 km"), -2.5, 1e-12);
    T_CHECK_REL(conv(sys, U, "/bearings/1/k/0/0", "150 MN/m"), 1.5e8, 1e-12);
    T_CHECK_REL(conv(sys, U, "/bearings/0/speed_table/2/k/1/0", "-3 kN/mm"), -3e6, 1e-12);
    T_CHECK_REL(conv(sys, U, "/bearings/0/c/1/1", "12 kN.s/mm"), 1.2e7, 1e-12);
    T_CHECK_REL(conv(sys, U, "/rigid_bodies/0/mass", "2.3 t"), 2300.0, 1e-12);
    T_CHECK_REL(conv(sys, U, "/rigid_bodies/0/Jp", "1.5 t.m2"), 1500.0, 1e-12);
    T_CHECK_REL(conv(sys, U, "/materials/steel/E", "210 GPa"), 2.1e11, 1e-12);
    T_CHECK_REL(conv(sys, U, "/materials/steel/rho", "7.85 g/cm3"), 7850.0, 1e-12);
    T_CHECK_REL(conv(sys, U, "/bearings/0/geometry/viscosity", "30 mPa.s"), 0.03, 1e-12);
    T_CHECK_REL(conv(sys, U, "/generator/air_gap", "22 mm"), 0.022, 1e-12);
    T_CHECK_REL(conv(sys, U, "/rigid_bodies/0/unbalance/eccentricity", "50 um"), 5e-5, 1e-12);
    T_CHECK_REL(conv(sys, U, "/rigid_bodies/0/unbalance/eccentricity", "50 µm"), 5e-5, 1e-12);
    /* *_rpm, *_deg, *_hz members keep their unit (STYLE U1) */
    T_CHECK_REL(conv(sys, U, "/rated_speed_rpm", "300 rpm"), 300.0, 1e-12);
    T_CHECK_REL(conv(sys, U, "/rated_speed_rpm", "10 rad/s"), 10.0 * 60.0 / (2.0 * PI), 1e-12);
    T_CHECK_REL(conv(sys, U, "/rated_speed_rpm", "2.5 rev/s"), 150.0, 1e-12);
    T_CHECK_REL(conv(sys, U, "/damping/mass_proportional", "0.6 1/min"), 0.01, 1e-12);
    T_CHECK_REL(conv(sys, U, "/shaft/sections/0/length", "2.5m"), 2.5, 1e-12);
    T_CHECK_REL(conv(sys, U, "/rigid_bodies/0/unbalance/phase_deg", "0.5 rad"), 0.5 * 180.0 / PI,
                1e-12);
    T_CHECK_REL(conv(sys, U, "/rigid_bodies/0/unbalance/phase_deg", "30 deg"), 30.0, 1e-12);
    T_CHECK_REL(conv(sys, R, "/speed_rpm/to", "500 rpm"), 500.0, 1e-12);
    T_CHECK_REL(conv(sys, R, "/lowpass_hz", "0.03 kHz"), 30.0, 1e-12);
    T_CHECK_REL(conv(sys, M, "/sample_rate_hz", "2 kHz"), 2000.0, 1e-12);
    T_CHECK_REL(conv(sys, M, "/power_mw", "45000 kW"), 45.0, 1e-12);
    T_CHECK_REL(conv(sys, M, "/channels/3/area", "12 cm2"), 1.2e-3, 1e-12);
    /* fields without a dimension take plain numbers only */
    T_CHECK(api_quantity_field(U, "/shaft/sections/0/elements") == NULL);
    T_CHECK(api_quantity_field(U, "/materials/steel/nu") == NULL);
    T_CHECK(api_quantity_field(R, "/modes") == NULL);
    T_CHECK(api_quantity_field(U, "/bearings/0/k/0") == NULL);
    ut_free_system(sys);
}

/* text at ptr refused with a message containing want. */
static void refused_at(
    ut_system *sys, api_doc kind, const char *ptr, const char *text, const char *want, int line)
{
    const api_dim *dim = api_quantity_field(kind, ptr);
    double v = 0;
    char msg[256] = "";
    core_code rc = dim ? api_quantity_convert(sys, dim, text, &v, msg, sizeof msg) : CORE_OK;
    if (rc == API_E_SCHEMA && strstr(msg, want)) {
        t_pass();
        return;
    }
    t_fail(__FILE__, line, text, "want refusal with '%s'; got rc %d '%s'", want, (int)rc, msg);
}
#define REFUSED(kind, ptr, text, want) refused_at(sys, kind, ptr, text, want, __LINE__)

T_TEST(quantity_wrong_dimension_refused)
{
    ut_system *sys = load();
    if (!sys)
        return;
    const api_doc U = API_DOC_UNIT, R = API_DOC_REQUEST;
    REFUSED(U, "/shaft/sections/0/outer_diameter", "2.3 kg",
            "expected a length (m), got kg (a mass)");
    REFUSED(U, "/bearings/0/k/0/0", "150 MN", "expected a stiffness");
    REFUSED(U, "/bearings/0/k/0/0", "150 MN", "got MN (a force)");
    REFUSED(U, "/materials/s/rho", "7850 kg", "expected a density");
    REFUSED(U, "/shaft/sections/0/length", "1000", "must be a number or a length");
    REFUSED(U, "/shaft/sections/0/length", "mm", "must be a number or a length");
    REFUSED(U, "/shaft/sections/0/length", "0x10 m", "unknown unit");
    REFUSED(U, "/shaft/sections/0/length", "1000 furlongz", "unknown unit");
    /* numbers inside the unit would be factors to UDUNITS-2: "1 000 mm" is not 0 m */
    REFUSED(U, "/shaft/sections/0/length", "1 000 mm", "must be one number and a unit");
    REFUSED(U, "/shaft/sections/0/length", "2 3 m", "must be one number and a unit");
    /* rotational speed against frequency: UDUNITS-2 would take 1 Hz as 1 rad/s */
    REFUSED(U, "/rated_speed_rpm", "5 Hz", "needs an angle in its unit");
    REFUSED(U, "/rated_speed_rpm", "300 1/min", "needs an angle in its unit");
    REFUSED(R, "/lowpass_hz", "300 rpm", "a frequency is given in Hz");
    REFUSED(U, "/rigid_bodies/0/unbalance/phase_deg", "30 %", "an angle needs an angle unit");
    REFUSED(R, "/speed_rpm", "300 m/s", "expected a rotational speed (rpm), got m/s");
    REFUSED(U, "/shaft/sections/0/length", "5 Hz", "got Hz (a frequency or rotational speed)");
    /* UDUNITS-2 converts reciprocals (1/m to m, Hz to s): never here */
    REFUSED(U, "/shaft/sections/0/length", "5 1/m", "expected a length (m), got 1/m");
    REFUSED(U, "/damping/stiffness_proportional", "0.5 Hz", "expected a time (s), got Hz");
    REFUSED(U, "/rated_speed_rpm", "2 s", "expected a rotational speed (rpm), got s (a time)");
    REFUSED(R, "/speed_rpm", "300 rad/m", "expected a rotational speed (rpm), got rad/m");
    ut_free_system(sys);
}

/* A small valid unit; the arguments are substituted as JSON values (numbers or strings). */
static char *
unit_text(const char *len, const char *od, const char *rho, const char *k, const char *mass)
{
    static const char fmt[] =
        "{\"name\": \"q\", \"rated_speed_rpm\": 150,"
        " \"materials\": {\"steel\": {\"E\": 2.1e11, \"nu\": 0.3, \"rho\": %s}},"
        " \"shaft\": {\"sections\": [{\"length\": %s, \"outer_diameter\": %s,"
        " \"material\": \"steel\", \"elements\": 4}]},"
        " \"rigid_bodies\": [{\"name\": \"rotor\", \"z\": 1.0, \"mass\": %s}],"
        " \"bearings\": [{\"name\": \"a\", \"z\": 0, \"k\": [[%s, 0], [0, %s]]},"
        " {\"name\": \"b\", \"z\": 2.0, \"k\": [[%s, 0], [0, %s]]}]}";
    size_t n = sizeof fmt + strlen(len) + strlen(od) + strlen(rho) + 4 * strlen(k) + strlen(mass);
    char *s = malloc(n);
    if (s)
        snprintf(s, n, fmt, rho, len, od, mass, k, k, k, k);
    return s;
}

T_TEST(quantity_resolve_unit_in_mm)
{
    ut_system *sys = load();
    if (!sys)
        return;
    /* the shaft typed in millimetres, the bearings in MN/m, the density in g/cm3 */
    char *text =
        unit_text("\"2000 mm\"", "\"600 mm\"", "\"7.85 g/cm3\"", "\"150 MN/m\"", "\"20 t\"");
    char *si = NULL;
    size_t si_len = 0;
    api_report rep;
    api_report_init(&rep);
    T_CHECK_EQ(api_quantity_resolve_text(sys, API_DOC_UNIT, text, strlen(text), &si, &si_len, &rep),
               CORE_OK);
    T_CHECK(si != NULL);
    api_unit *u = NULL;
    if (si)
        T_CHECK_EQ(api_unit_parse(si, si_len, &u, &rep), CORE_OK);
    const core_unit *cu = api_unit_core(u);
    if (cu) {
        T_CHECK_REL(cu->sections[0].length, 2.0, 1e-12);
        T_CHECK_REL(cu->sections[0].outer_diameter, 0.6, 1e-12);
        T_CHECK_REL(cu->sections[0].rho, 7850.0, 1e-12);
        T_CHECK_REL(cu->bodies[0].mass, 20000.0, 1e-12);
        T_CHECK_REL(cu->bearings[1].coef.k[1][1], 1.5e8, 1e-12);
    }
    /* the same analysis as the unit typed in SI: identical results */
    char *plain = unit_text("2.0", "0.6", "7850", "1.5e8", "20000");
    const char *req = "{\"type\": \"modal\", \"speed_rpm\": 150, \"modes\": 4}";
    char *r1 = si ? t_job_run(si, req, 1, 0, NULL) : NULL;
    char *r2 = t_job_run(plain, req, 1, 0, NULL);
    T_CHECK(r1 && r2 && strcmp(r1, r2) == 0);
    T_CHECK(r1 && !strstr(r1, "\"warnings\""));
    api_free(r1);
    api_free(r2);
    free(plain);
    api_unit_destroy(u);
    api_free(si);
    free(text);
    ut_free_system(sys);
}

T_TEST(quantity_resolve_errors_at_pointer)
{
    ut_system *sys = load();
    if (!sys)
        return;
    char *text = unit_text("\"2 m\"", "\"0.6 kg\"", "7850", "\"150 MN/m\"", "\"20 t\"");
    char *si = (char *)text; /* must be reset */
    size_t si_len = 1;
    api_report rep;
    api_report_init(&rep);
    T_CHECK_EQ(api_quantity_resolve_text(sys, API_DOC_UNIT, text, strlen(text), &si, &si_len, &rep),
               API_E_SCHEMA);
    T_CHECK(si == NULL);
    T_CHECK_EQ(rep.n, 1);
    T_CHECK_STR(rep.errors[0].where, "/shaft/sections/0/outer_diameter");
    T_CHECK(strstr(rep.errors[0].detail, "expected a length (m), got kg (a mass)") != NULL);
    /* without a unit database every quantity string is refused at its pointer */
    api_report_init(&rep);
    T_CHECK_EQ(
        api_quantity_resolve_text(NULL, API_DOC_UNIT, text, strlen(text), &si, &si_len, &rep),
        API_E_SCHEMA);
    T_CHECK_EQ(rep.n, 7); /* length, outer_diameter, mass and the four k entries */
    T_CHECK_STR(rep.errors[0].where, "/shaft/sections/0/length");
    T_CHECK(strstr(rep.errors[0].detail, "quantities with units are unavailable") != NULL);
    free(text);
    /* a plain-number document is left alone: nothing to print */
    char *plain = unit_text("2", "0.6", "7850", "1.5e8", "20000");
    api_report_init(&rep);
    T_CHECK_EQ(
        api_quantity_resolve_text(sys, API_DOC_UNIT, plain, strlen(plain), &si, &si_len, &rep),
        CORE_OK);
    T_CHECK(si == NULL);
    /* a string where the field has no dimension stays for the parser to refuse */
    const char *elems = "{\"shaft\": {\"sections\": [{\"elements\": \"4 m\"}]}}";
    api_report_init(&rep);
    T_CHECK_EQ(
        api_quantity_resolve_text(sys, API_DOC_UNIT, elems, strlen(elems), &si, &si_len, &rep),
        CORE_OK);
    T_CHECK_EQ(rep.n, 0);
    free(plain);
    ut_free_system(sys);
}

T_TEST(quantity_sweep_values_take_the_unit_fields_dimension)
{
    ut_system *sys = load();
    if (!sys)
        return;
    const char *req =
        "{\"type\": \"sweep\", \"parameters\": ["
        "{\"pointer\": \"/bearings/0/k/0/0\", \"values\": [\"100 MN/m\", 2e8, \"0.3 GN/m\"]},"
        "{\"pointers\": [\"/shaft/sections/0/outer_diameter\"], \"from\": \"500 mm\","
        " \"to\": \"0.7 m\", \"steps\": 3}],"
        " \"analysis\": {\"type\": \"modal\", \"speed_rpm\": \"150 rpm\"}}";
    char *si = NULL;
    size_t si_len = 0;
    api_report rep;
    api_report_init(&rep);
    T_CHECK_EQ(
        api_quantity_resolve_text(sys, API_DOC_REQUEST, req, strlen(req), &si, &si_len, &rep),
        CORE_OK);
    cJSON *doc = si ? cJSON_Parse(si) : NULL;
    const cJSON *p0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "parameters"), 0);
    const cJSON *p1 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "parameters"), 1);
    const cJSON *vals = cJSON_GetObjectItemCaseSensitive(p0, "values");
    T_CHECK_REL(cJSON_GetArrayItem(vals, 0)->valuedouble, 1e8, 1e-12);
    T_CHECK_REL(cJSON_GetArrayItem(vals, 2)->valuedouble, 3e8, 1e-12);
    T_CHECK_REL(cJSON_GetObjectItemCaseSensitive(p1, "from")->valuedouble, 0.5, 1e-12);
    T_CHECK_REL(cJSON_GetObjectItemCaseSensitive(p1, "to")->valuedouble, 0.7, 1e-12);
    T_CHECK_REL(cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "analysis"),
                                                 "speed_rpm")
                    ->valuedouble,
                150.0, 1e-12);
    cJSON_Delete(doc);
    api_free(si);
    /* a length where the parameter sets a stiffness */
    const char *bad = "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
                      "\"/bearings/0/k/1/1\", \"values\": [\"10 mm\"]}]}";
    api_report_init(&rep);
    T_CHECK_EQ(
        api_quantity_resolve_text(sys, API_DOC_REQUEST, bad, strlen(bad), &si, &si_len, &rep),
        API_E_SCHEMA);
    T_CHECK_STR(rep.errors[0].where, "/parameters/0/values/0");
    T_CHECK(strstr(rep.errors[0].detail, "expected a stiffness") != NULL);
    ut_free_system(sys);
}

/* Index of the warning at pointer ptr in a warnings array, -1 when none. */
static int warning_at(const cJSON *arr, const char *doc, const char *ptr)
{
    int i = 0;
    for (const cJSON *w = arr ? arr->child : NULL; w; w = w->next, i++) {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(w, "pointer");
        const cJSON *d = cJSON_GetObjectItemCaseSensitive(w, "document");
        if (cJSON_IsString(p) && strcmp(p->valuestring, ptr) == 0 && cJSON_IsString(d) &&
            strcmp(d->valuestring, doc) == 0)
            return i;
    }
    return -1;
}

T_TEST(quantity_plausibility_warnings)
{
    /* millimetres typed as metres: valid (a 600 m thick shaft), but worth a warning */
    char *text = unit_text("2000", "600", "0", "150000", "20000");
    const char *req = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 3600, "
                      "\"steps\": 3}, \"modes\": 2}";
    api_unit *u = NULL;
    api_report rep;
    T_CHECK_EQ(api_unit_parse(text, strlen(text), &u, &rep), CORE_OK);
    api_unit_destroy(u);
    char *w = NULL;
    T_CHECK_EQ(api_plausible_warnings_text(text, strlen(text), req, strlen(req), &w), CORE_OK);
    cJSON *arr = w ? cJSON_Parse(w) : NULL;
    T_CHECK(cJSON_IsArray(arr));
    T_CHECK(warning_at(arr, "unit", "/shaft/sections/0/outer_diameter") >= 0);
    T_CHECK(warning_at(arr, "unit", "/shaft/sections/0/length") >= 0);
    T_CHECK(warning_at(arr, "unit", "/bearings/0/k/0/0") < 0);    /* 1.5e5 N/m: inside */
    T_CHECK(warning_at(arr, "unit", "/materials/steel/rho") < 0); /* 0: a massless material */
    T_CHECK(warning_at(arr, "request", "/speed_rpm/to") >= 0);
    T_CHECK_EQ(cJSON_GetArraySize(arr), 3);
    int i = warning_at(arr, "unit", "/shaft/sections/0/outer_diameter");
    const cJSON *one = cJSON_GetArrayItem(arr, i);
    T_CHECK_ABS(cJSON_GetObjectItemCaseSensitive(one, "value")->valuedouble, 600.0, 0);
    T_CHECK(strstr(cJSON_GetObjectItemCaseSensitive(one, "message")->valuestring,
                   "outside the plausible range [0.01, 10] m") != NULL);
    cJSON_Delete(arr);
    api_free(w);
    free(text);
    /* the edges: 1e5 and 1e12 N/m are plausible, just outside is not; density 500 is low */
    text = unit_text("2", "0.6", "500", "99999", "20000");
    T_CHECK_EQ(api_plausible_warnings_text(text, strlen(text), NULL, 0, &w), CORE_OK);
    arr = w ? cJSON_Parse(w) : NULL;
    T_CHECK(warning_at(arr, "unit", "/bearings/0/k/0/0") >= 0);
    T_CHECK(warning_at(arr, "unit", "/bearings/1/k/1/1") >= 0);
    T_CHECK(warning_at(arr, "unit", "/bearings/0/k/0/1") < 0); /* cross-coupling: any value */
    T_CHECK(warning_at(arr, "unit", "/materials/steel/rho") >= 0);
    T_CHECK_EQ(cJSON_GetArraySize(arr), 5);
    cJSON_Delete(arr);
    api_free(w);
    free(text);
    text = unit_text("2", "0.6", "7850", "1e12", "20000");
    T_CHECK_EQ(api_plausible_warnings_text(text, strlen(text), NULL, 0, &w), CORE_OK);
    T_CHECK(w == NULL);
    free(text);
}

T_TEST(quantity_warnings_in_job_result)
{
    /* a 15 m thick shaft section: the modal result carries the warning, values unchanged */
    char *text = unit_text("2", "15", "7850", "1.5e8", "20000");
    const char *req = "{\"type\": \"modal\", \"speed_rpm\": 150, \"modes\": 2}";
    char *res = t_job_run(text, req, 1, 0, NULL);
    cJSON *doc = res ? cJSON_Parse(res) : NULL;
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(doc, "warnings");
    T_CHECK(cJSON_IsArray(arr) && cJSON_GetArraySize(arr) == 1);
    T_CHECK(warning_at(arr, "unit", "/shaft/sections/0/outer_diameter") == 0);
    T_CHECK(cJSON_GetObjectItemCaseSensitive(doc, "modes") != NULL);
    cJSON_Delete(doc);
    api_free(res);
    free(text);
}

/* Out of memory at every allocation of ours (test builds: core_fault_arm): NOMEM, nothing
 * half-made; once no fault hits, the normal result. */
T_TEST(quantity_out_of_memory)
{
    ut_system *sys = load();
    if (!sys)
        return;
    char *text =
        unit_text("\"2000 mm\"", "\"600 mm\"", "\"7.85 g/cm3\"", "\"150 MN/m\"", "\"20 t\"");
    for (long n = 1; n < 100; n++) {
        char *si = NULL, *w = NULL;
        size_t si_len = 0;
        api_report rep;
        api_report_init(&rep);
        core_fault_arm(n);
        core_code rc =
            api_quantity_resolve_text(sys, API_DOC_UNIT, text, strlen(text), &si, &si_len, &rep);
        int hit = core_fault_hit();
        core_fault_arm(n);
        core_code rw = si ? api_plausible_warnings_text(si, si_len, NULL, 0, &w) : CORE_OK;
        int hit_w = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(si == NULL);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            T_CHECK(si != NULL);
            T_CHECK_EQ(rw, hit_w ? CORE_E_NOMEM : CORE_OK);
            T_CHECK(w == NULL); /* a plausible unit */
        }
        api_free(si);
        api_free(w);
        if (!hit && !hit_w)
            break;
    }
    free(text);
    ut_free_system(sys);
}
