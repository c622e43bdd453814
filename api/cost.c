/* api/cost.c — the work estimate of an analysis request (see api/cost.h). */
#include "api/cost.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/json_check.h"
#include "api/limits.h"

enum { MAX_TERMS = 8 };

/* The members that multiply the work, as JSON Pointers. */
typedef struct terms {
    size_t n;
    char ptr[MAX_TERMS][API_PTR_MAX];
} terms;

static void add_term(terms *t, const char *base, const char *member)
{
    if (t->n < MAX_TERMS)
        snprintf(t->ptr[t->n++], API_PTR_MAX, "%s%s", base, member);
}

static double eig_work(double n)
{
    double m = 2 * n;
    return 10 * m * m * m;
}

static double rev_work(double m)
{
    double s = 2 * m;
    return 350.0 * 2 * s * s;
}

static double num_or(const cJSON *o, const char *key, double dflt)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) && v->valuedouble > 0 ? v->valuedouble : dflt;
}

/* DOF integrated by a transient: the reduced model's masters, else all n. */
static double integrated_dof(const cJSON *a, double n)
{
    const cJSON *model = cJSON_GetObjectItemCaseSensitive(a, "model");
    if (!cJSON_IsString(model) || strcmp(model->valuestring, "reduced") != 0)
        return n;
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(a, "reduction"), "masters");
    const cJSON *nodes = cJSON_GetObjectItemCaseSensitive(m, "nodes");
    const cJSON *dofs = cJSON_GetObjectItemCaseSensitive(m, "dofs");
    double k = cJSON_IsArray(nodes)  ? 4.0 * cJSON_GetArraySize(nodes)
               : cJSON_IsArray(dofs) ? (double)cJSON_GetArraySize(dofs)
                                     : n;
    return k > 0 && k < n ? k : n;
}

/* Work of analysis a (at pointer base) on a model of n DOF; its multiplying members in t. */
static double analysis_work(const cJSON *a, const char *base, double n, terms *t)
{
    const cJSON *type = cJSON_GetObjectItemCaseSensitive(a, "type");
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(a, "speed_rpm");
    const char *ty = cJSON_IsString(type) ? type->valuestring : "";
    double steps = 1;
    if (cJSON_IsObject(sp)) {
        steps = num_or(sp, "steps", 1);
        add_term(t, base, "/speed_rpm/steps");
    }
    if (strcmp(ty, "modal") == 0 || strcmp(ty, "static") == 0)
        return eig_work(n);
    if (strcmp(ty, "campbell") == 0 || strcmp(ty, "unbalance_response") == 0)
        return steps * eig_work(n);
    if (strcmp(ty, "reduction") == 0)
        return steps * 2 * eig_work(n);
    if (strcmp(ty, "transient") == 0) {
        add_term(t, base, "/revolutions");
        return num_or(a, "revolutions", 0) * rev_work(integrated_dof(a, n)) + eig_work(n);
    }
    if (strcmp(ty, "bifurcation") == 0) {
        add_term(t, base, "/transient_revolutions");
        add_term(t, base, "/sections");
        double revs = num_or(a, "transient_revolutions", 0) + num_or(a, "sections", 0);
        return steps * (revs * rev_work(integrated_dof(a, n)) + eig_work(n));
    }
    if (strcmp(ty, "sweep") == 0) {
        double points = 1;
        const cJSON *ps = cJSON_GetObjectItemCaseSensitive(a, "parameters");
        int i = 0;
        for (const cJSON *p = cJSON_IsArray(ps) ? ps->child : NULL; p; p = p->next, i++) {
            char m[40];
            snprintf(m, sizeof m, "/parameters/%d/steps", i);
            add_term(t, base, m);
            points *= num_or(p, "steps", 1);
        }
        char inner[API_PTR_MAX];
        snprintf(inner, sizeof inner, "%s/analysis", base);
        return points * analysis_work(cJSON_GetObjectItemCaseSensitive(a, "analysis"), inner, n, t);
    }
    return 0;
}

core_code api_request_cost(
    const char *request_json, size_t len, const core_unit *u, double *work, api_report *rep)
{
    *work = 0;
    api_report_init(rep);
    cJSON *req = cJSON_ParseWithLengthOpts(request_json, len, NULL, 0);
    if (!req || !u)
        goto out;
    /* nodes as api/limits.h counts them: element ends plus one per component */
    double nodes = 3.0 + (double)u->n_bodies + (double)u->n_bearings;
    for (size_t i = 0; i < u->n_sections; i++)
        nodes += (double)u->sections[i].elements;
    terms t = {0};
    *work = analysis_work(req, "", 4.0 * nodes, &t);
    if (*work > API_MAX_JOB_WORK) {
        for (size_t i = 0; i < t.n; i++)
            api_report_add(rep, API_E_SCHEMA, t.ptr[i],
                           "multiplies the estimated work to %.2g floating-point operations "
                           "(%.0f DOF), over the server's cap of %.2g: make it smaller",
                           *work, 4.0 * nodes, API_MAX_JOB_WORK);
        if (t.n == 0)
            api_report_add(rep, API_E_SCHEMA, "",
                           "the estimated work of %.2g floating-point operations is over the "
                           "server's cap of %.2g",
                           *work, API_MAX_JOB_WORK);
    }
out:
    cJSON_Delete(req);
    return rep->n ? API_E_SCHEMA : CORE_OK;
}
