/* tests/api/test_mass_properties.c — the "mass_properties" analysis end to end (the analysis
 * table's demonstration row, api/README.md "Adding an analysis"): a unit of one solid steel
 * section and one rigid body against the hollow-cylinder closed form, the request's member
 * check, the plot and table through the plot table, and out-of-memory at every allocation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "core/const.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

/* 4 m of 0.6 m solid steel (rho 7800) in 4 elements; a 20 t body at z = 1 m; two bearings */
static const char unit_json[] =
    "{\"name\":\"test rotor\",\"materials\":{\"steel\":{\"E\":2.1e11,\"nu\":0.3,\"rho\":7800}},"
    "\"shaft\":{\"sections\":[{\"length\":4,\"outer_diameter\":0.6,\"material\":\"steel\","
    "\"elements\":4}]},"
    "\"rigid_bodies\":[{\"name\":\"rotor\",\"z\":1,\"mass\":20000,\"Jp\":30000,\"Jt\":16000}],"
    "\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[1e9,0],[0,1e9]]},"
    "{\"name\":\"lower\",\"z\":4,\"k\":[[1e9,0],[0,1e9]]}]}";

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

T_TEST(mass_properties_closed_form)
{
    char *json = t_job_run(unit_json, "{\"type\":\"mass_properties\"}", 1, 0, NULL);
    if (!json)
        return;
    cJSON *doc = cJSON_Parse(json);
    double ms = 7800.0 * CORE_PI * 0.36 / 4 * 4.0, m = ms + 20000.0;
    double zc = (ms * 2.0 + 20000.0 * 1.0) / m;
    T_CHECK_REL(num(doc, "shaft_mass"), ms, 1e-14);
    T_CHECK_REL(num(doc, "mass"), m, 1e-14);
    T_CHECK_REL(num(doc, "weight"), m * 9.80665, 1e-14);
    T_CHECK_REL(num(doc, "center_of_gravity_z"), zc, 1e-14);
    T_CHECK_REL(num(doc, "polar_moment"), ms * 0.36 / 8 + 30000.0, 1e-14);
    T_CHECK_REL(num(doc, "transverse_moment_cg"),
                ms * (0.36 / 16 + 16.0 / 12) + ms * (2 - zc) * (2 - zc) + 16000.0 +
                    20000.0 * (1 - zc) * (1 - zc),
                1e-13);
    const cJSON *secs = cJSON_GetObjectItemCaseSensitive(doc, "sections");
    T_CHECK_EQ(cJSON_GetArraySize(secs), 1);
    T_CHECK_REL(num(cJSON_GetArrayItem(secs, 0), "z_to"), 4.0, 0);
    const cJSON *b0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "rigid_bodies"), 0);
    T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(b0, "name")->valuestring, "rotor");
    /* the plot room draws it from the result alone, and writes its table */
    const char *const *names = api_plot_names("mass_properties");
    T_CHECK(names && names[0] && strcmp(names[0], "mass-distribution") == 0);
    char *svg = NULL, *csv = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("mass_properties", json, strlen(json), unit_json, strlen(unit_json),
                            "mass-distribution", 0, &svg, &err),
               CORE_OK);
    T_CHECK(svg && t_svg_well_formed(svg));
    T_CHECK(svg && strstr(svg, "rotor 20 t") != NULL);
    T_CHECK(svg && strstr(svg, "test rotor") != NULL);
    T_CHECK_EQ(api_result_csv("mass_properties", json, strlen(json), &csv, &err), CORE_OK);
    T_CHECK(csv && strncmp(csv, "part,name,z_from_m,z_to_m,mass_kg\r\nsection,1,0,4,", 48) == 0);
    T_CHECK(csv && strstr(csv, "\r\nrigid_body,rotor,1,1,20000\r\n") != NULL);
    api_free(svg);
    api_free(csv);
    cJSON_Delete(doc);
    api_free(json);
}

T_TEST(mass_properties_refuses_members_and_survives_oom)
{
    t_job_refused(unit_json, "{\"type\":\"mass_properties\",\"speed_rpm\":100}", "/speed_rpm",
                  "unknown");
    T_CHECK(t_job_oom(unit_json, "{\"type\":\"mass_properties\"}", NULL, NULL, 1, 400) > 0);
}
