/* api/margins.c — separation margins of Campbell critical speeds (api/margins.h,
 * docs/separation_margins.md).
 *
 * The rule is that of API Standard 617, 7th edition (2002), Chapter 1, 2.6.2.10 (lateral
 * analysis: separation margins), which API RP 684, 2nd edition (2005), explains in its lateral
 * analysis chapter; with AF the amplification factor of the critical speed N_c (the result's
 * amplification_factor, 1/(2 zeta), api/result.c):
 *   AF < 2.5 (the result's critically_damped): no separation margin required;
 *   N_c below the minimum operating speed N_min:  SM = 100 (N_min - N_c) / N_min,
 *       required SM = 17 (1 - 1/(AF - 1.5)) %;
 *   N_c above the maximum continuous speed N_max: SM = 100 (N_c - N_max) / N_max,
 *       required SM = 10 + 17 (1 - 1/(AF - 1.5)) %;
 *   N_c within [N_min, N_max]: fails (unless AF < 2.5).
 * An undamped or unstable crossing (amplification_factor null) takes the AF -> infinity limit,
 * 17 % and 27 %. Only order-1 (synchronous, unbalance-excited) crossings are judged, as in
 * API 617; the others are listed with verdict "not_assessed". A hydro unit's operating range
 * is operating_speed_range_rpm, else the rated speed alone; criticals up to the runaway speed
 * matter (generators must survive runaway): every critical the sweep found is judged (one above
 * the runaway speed still needs its margin from the maximum continuous speed), and the result
 * says whether the sweep reached the runaway speed. */
#include "api/margins.h"

#include <math.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/json_build.h"
#include "api/limits.h"
#include "api/units.h"

#define SM_AF_MIN      2.5 /* below: critically damped, no margin (as API_CRITICALLY_DAMPED_ZETA) */
#define SM_BELOW_SCALE 17.0 /* % */
#define SM_ABOVE_BASE  10.0 /* % */

/* Required margin (%) for amplification factor af (NaN: undamped, the AF -> inf limit). */
static double required(double af, int above)
{
    double f = isnan(af) ? 1.0 : 1.0 - 1.0 / (af - 1.5);
    return (above ? SM_ABOVE_BASE : 0.0) + SM_BELOW_SCALE * f;
}

core_code api_margins_add(const api_unit *unit, double campbell_top_rpm, cJSON *doc, core_err *err)
{
    double lo, hi, runaway;
    api_unit_design_speeds(unit, &lo, &hi, &runaway);
    double rated = api_rad_s_to_rpm(api_unit_core(unit)->rated_speed);
    if (!(hi > 0)) {
        lo = hi = rated;
        if (!(rated > 0))
            return CORE_OK; /* nothing to judge against */
    }
    const cJSON *crit = cJSON_GetObjectItemCaseSensitive(doc, "critical_speeds");
    api_jb b = {CORE_OK, err, "separation margins"};
    if (!doc || !cJSON_IsArray(crit))
        return core_err_set(err, CORE_E_INVALID, "separation_margins", "not a Campbell result");
    cJSON *sm = api_jb_sub(&b, doc, "separation_margins");
    api_jb_str(&b, sm, "standard",
               "API 617 7th ed. (2002) Ch. 1 2.6.2.10; API RP 684 2nd ed. (2005)");
    cJSON *range = api_jb_sub(&b, sm, "operating_speed_range_rpm");
    api_jb_num(&b, range, "min", lo);
    api_jb_num(&b, range, "max", hi);
    if (runaway > 0)
        api_jb_num(&b, sm, "runaway_speed_rpm", runaway);
    else
        api_jb_null(&b, sm, "runaway_speed_rpm");
    api_jb_num(&b, sm, "campbell_to_rpm", campbell_top_rpm);
    /* the sweep must reach the runaway speed to have found every critical the unit can meet */
    if (runaway > 0)
        api_jb_bool(&b, sm, "covers_runaway", campbell_top_rpm >= runaway);
    else
        api_jb_null(&b, sm, "covers_runaway");
    cJSON *out = api_jb_arr(&b, sm, "critical_speeds");
    int fail = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, crit)
    {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(c, "speed_rpm");
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(c, "order");
        const cJSON *a = cJSON_GetObjectItemCaseSensitive(c, "amplification_factor");
        const cJSON *cd = cJSON_GetObjectItemCaseSensitive(c, "critically_damped");
        if (!cJSON_IsNumber(v) || !cJSON_IsNumber(o))
            continue;
        double n = api_json_printed(v->valuedouble);
        double af = cJSON_IsNumber(a) ? api_json_printed(a->valuedouble) : NAN;
        cJSON *e = api_jb_push_obj(&b, out);
        api_jb_num(&b, e, "order", o->valuedouble);
        const cJSON *md = cJSON_GetObjectItemCaseSensitive(c, "mode");
        const cJSON *wh = cJSON_GetObjectItemCaseSensitive(c, "whirl");
        if (cJSON_IsNumber(md))
            api_jb_num(&b, e, "mode", md->valuedouble);
        if (cJSON_IsString(wh))
            api_jb_str(&b, e, "whirl", wh->valuestring);
        api_jb_num(&b, e, "speed_rpm", n);
        if (isnan(af))
            api_jb_null(&b, e, "amplification_factor");
        else
            api_jb_num(&b, e, "amplification_factor", af);
        const char *region = n < lo ? "below" : n > hi ? "above" : "within";
        api_jb_str(&b, e, "region", region);
        double margin = n < lo ? 100.0 * (lo - n) / lo : n > hi ? 100.0 * (n - hi) / hi : 0.0;
        api_jb_num(&b, e, "margin_percent", margin);
        const char *verdict;
        if (o->valuedouble != 1.0) {
            verdict = "not_assessed";
            api_jb_null(&b, e, "required_margin_percent");
        } else if (cJSON_IsTrue(cd) || (!isnan(af) && af < SM_AF_MIN)) {
            verdict = "pass"; /* critically damped: no margin required */
            api_jb_num(&b, e, "required_margin_percent", 0.0);
        } else if (n >= lo && n <= hi) {
            verdict = "fail";
            api_jb_null(&b, e, "required_margin_percent");
        } else {
            double req = required(af, n > hi);
            api_jb_num(&b, e, "required_margin_percent", req);
            verdict = margin >= req ? "pass" : "fail";
        }
        fail |= strcmp(verdict, "fail") == 0;
        api_jb_str(&b, e, "verdict", verdict);
    }
    api_jb_str(&b, sm, "verdict", fail ? "fail" : "pass");
    return b.rc;
}
