/* tests/api/test_margins.c — separation margins of Campbell critical speeds (api/margins.c,
 * docs/separation_margins.md) on a hand-made Campbell result, against the API 617 rule worked
 * by hand: operating range 500..650 rpm, runaway 1100 rpm.
 *   300 rpm, AF 5:   below, SM = 40 %, required 17 (1 - 1/3.5) = 12.142857 %  -> pass
 *   480 rpm, AF 4:   below, SM = 4 %,  required 17 (1 - 1/2.5) = 6.8 %        -> fail
 *   560 rpm, AF 10:  within                                                   -> fail
 *   700 rpm, AF 3:   above, SM = 7.6923 %, required 10 + 17/3 = 15.6667 %     -> fail
 *   800 rpm, AF 2:   critically damped, required 0                            -> pass
 *   900 rpm, AF null: above, SM = 38.4615 %, required 27 % (AF -> inf)        -> pass
 *   600 rpm, order 2: not assessed */
#include <math.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/margins.h"
#include "api/unit.h"
#include "core/mem.h"
#include "tests/t.h"

static const char unit_json[] =
    "{\"rated_speed_rpm\": 600, \"operating_speed_range_rpm\": {\"min\": 500, \"max\": 650},"
    " \"runaway_speed_rpm\": 1100,"
    " \"materials\": {\"steel\": {\"E\": 2e11, \"nu\": 0.3, \"rho\": 7850}},"
    " \"shaft\": {\"sections\": [{\"length\": 2, \"outer_diameter\": 0.4, \"material\": "
    "\"steel\"}]},"
    " \"bearings\": [{\"z\": 0, \"k\": [[1e8, 0], [0, 1e8]]}, {\"z\": 2, \"k\": [[1e8, 0], [0, "
    "1e8]]}]}";

#define CRIT(n, o, af, cd)                                                                         \
    "{\"order\": " #o ", \"mode\": 0, \"whirl\": \"forward\", \"speed_rpm\": " #n                  \
    ", \"amplification_factor\": " #af ", \"critically_damped\": " #cd "}"

static const char result_json[] =
    "{\"speed_rpm\": [0, 1000], \"critical_speeds\": [" CRIT(300, 1, 5, false) "," CRIT(
        480,
        1,
        4,
        false) "," CRIT(560,
                        1,
                        10,
                        false) "," CRIT(700,
                                        1,
                                        3,
                                        false) "," CRIT(800,
                                                        1,
                                                        2,
                                                        true) "," CRIT(900,
                                                                       1,
                                                                       null,
                                                                       false) "," CRIT(600,
                                                                                       2,
                                                                                       6,
                                                                                       false) "]}";

T_TEST(margins_api617_by_hand)
{
    api_unit *u = NULL;
    api_report rep;
    T_CHECK_EQ(api_unit_parse(unit_json, strlen(unit_json), &u, &rep), CORE_OK);
    if (!u)
        return;
    cJSON *doc = cJSON_Parse(result_json);
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_margins_add(u, 1000, doc, &err), CORE_OK);
    const cJSON *sm = cJSON_GetObjectItem(doc, "separation_margins");
    T_CHECK(sm != NULL);
    T_CHECK_STR(cJSON_GetObjectItem(sm, "verdict")->valuestring, "fail");
    T_CHECK(cJSON_IsFalse(cJSON_GetObjectItem(sm, "covers_runaway"))); /* 1000 < 1100 */
    const cJSON *cs = cJSON_GetObjectItem(sm, "critical_speeds");
    T_CHECK_EQ(cJSON_GetArraySize(cs), 7);
    const char *verdict[7] = {"pass", "fail", "fail", "fail", "pass", "pass", "not_assessed"};
    const char *region[7] = {"below", "below", "within", "above", "above", "above", "within"};
    const double margin[7] = {40, 4, 0, 100.0 * 50 / 650, 100.0 * 150 / 650, 100.0 * 250 / 650, 0};
    const double req[7] = {
        17 * (1 - 1 / 3.5), 17 * (1 - 1 / 2.5), NAN, 10 + 17 * (1 - 1 / 1.5), 0, 27, NAN};
    for (int i = 0; i < 7 && i < cJSON_GetArraySize(cs); i++) {
        const cJSON *e = cJSON_GetArrayItem(cs, i);
        T_CHECK_STR(cJSON_GetObjectItem(e, "verdict")->valuestring, verdict[i]);
        T_CHECK_STR(cJSON_GetObjectItem(e, "region")->valuestring, region[i]);
        T_CHECK_REL(cJSON_GetObjectItem(e, "margin_percent")->valuedouble, margin[i], 1e-12);
        const cJSON *r = cJSON_GetObjectItem(e, "required_margin_percent");
        if (isnan(req[i]))
            T_CHECK(cJSON_IsNull(r));
        else
            T_CHECK_REL(r->valuedouble, req[i], 1e-12);
    }
    cJSON_Delete(doc);
    /* a document without critical speeds is not a Campbell result */
    cJSON *other = cJSON_Parse("{\"modes\":[]}");
    core_err_clear(&err);
    T_CHECK_EQ(api_margins_add(u, 1000, other, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "separation_margins");
    cJSON_Delete(other);
    api_unit_destroy(u);
}
