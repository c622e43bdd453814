/* api/bearing_support.c — "support" of a bearing in the unit JSON (api/support_int.h).
 *
 * A support (the papers' spoked bracket, A and C) is a mass between the bearing and ground on
 * a spring and damper: the bearing (typed k/c, speed_table or geometry alike) then acts
 * between the journal and the support (core/fe.h). */
#include "api/support_int.h"

#include <string.h>

#include "api/json_check.h"

/* m[row][col] from [[xx, xy], [yx, yy]] at ptr; diag_pos: direct coefficients must be > 0
 * (stiffness to ground), else >= 0. Returns 1 when fully valid. */
static int matrix(const cJSON *item, const char *ptr, double m[2][2], int diag_pos, api_report *rep)
{
    static const char msg[] = "must be a 2x2 matrix [[xx, xy], [yx, yy]]";
    if (!cJSON_IsArray(item) || cJSON_GetArraySize(item) != 2) {
        api_json_error(rep, ptr, NULL, "%s", msg);
        return 0;
    }
    int ok = 1;
    for (int r = 0; r < 2; r++) {
        const cJSON *row = cJSON_GetArrayItem(item, r);
        char rp[API_PTR_MAX];
        api_ptr_index(rp, ptr, (size_t)r);
        if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != 2) {
            api_json_error(rep, rp, NULL, "%s", msg);
            ok = 0;
            continue;
        }
        for (int k = 0; k < 2; k++) {
            char ep[API_PTR_MAX];
            api_ptr_index(ep, rp, (size_t)k);
            double v = 0;
            if (api_json_number_value(cJSON_GetArrayItem(row, k), ep, API_ANY, &v, rep) !=
                API_GOT_OK) {
                ok = 0;
                continue;
            }
            if (r == k && (diag_pos ? !(v > 0) : v < 0)) {
                api_json_error(rep, ep, NULL,
                               diag_pos ? "direct support stiffness must be > 0 (got %g)"
                                        : "direct coefficient must be >= 0 (got %g)",
                               v);
                ok = 0;
                continue;
            }
            m[r][k] = v;
        }
    }
    return ok;
}

int api_bearing_support_parse(const cJSON *item, const char *ptr, core_bearing *b, api_report *rep)
{
    static const char *const allowed[] = {"k", "c", "m"};
    const cJSON *sup = cJSON_GetObjectItemCaseSensitive(item, "support");
    if (!sup)
        return 1;
    char sp[API_PTR_MAX], p[API_PTR_MAX];
    api_ptr_key(sp, ptr, "support");
    if (!cJSON_IsObject(sup)) {
        api_json_error(rep, sp, NULL, "must be an object {\"k\", \"c\", \"m\"}");
        return 0;
    }
    int ok = api_json_check_members(sup, sp, allowed, sizeof allowed / sizeof allowed[0], rep) == 0;
    double k[2][2] = {{0, 0}, {0, 0}}, c[2][2] = {{0, 0}, {0, 0}}, m = 0;
    const cJSON *ki = cJSON_GetObjectItemCaseSensitive(sup, "k");
    if (!ki) {
        api_json_error(rep, sp, "k", "is required (support stiffness to ground, N/m)");
        ok = 0;
    } else {
        api_ptr_key(p, sp, "k");
        ok &= matrix(ki, p, k, 1, rep);
    }
    const cJSON *ci = cJSON_GetObjectItemCaseSensitive(sup, "c");
    if (ci) {
        api_ptr_key(p, sp, "c");
        ok &= matrix(ci, p, c, 0, rep);
    }
    if (api_json_get_number(sup, sp, "m", API_OPTIONAL, API_NONNEG, &m, rep) == API_GOT_BAD)
        ok = 0;
    if (!ok)
        return 0;
    b->has_support = 1;
    memcpy(b->support_k, k, sizeof k);
    memcpy(b->support_c, c, sizeof c);
    b->support_m = m;
    return 1;
}
