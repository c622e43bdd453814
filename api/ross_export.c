/* api/ross_export.c — hydrorotor units to ROSS rotor files (api/ross.h): one ShaftElement per
 * element of the unit's mesh with its section's material, DiskElement per rigid body and
 * BearingElement per bearing with typed coefficients (constants or over the speed table's
 * frequencies); what ROSS cannot carry is a warning naming the unit's member (api_ross_warn). */
#include "api/ross.h"
#include "api/ross_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/bearing_int.h"
#include "api/job.h"
#include "api/json_build.h"
#include "api/limits.h"
#include "api/unit.h"
#include "api/units.h"
#include "core/fe.h"
#include "core/mem.h"

#define ROSS_VERSION "2.0.0" /* the format version export writes */

/* A ROSS coefficient: the constant, or the list over the speed table's rows. */
static cJSON *coef_value(const core_bearing *b, int q, int i, int j)
{
    if (b->n_table == 0) {
        const double(*mm)[2] = q == 0 ? b->coef.k : q == 1 ? b->coef.c : b->coef.m;
        return cJSON_CreateNumber(mm[i][j]);
    }
    cJSON *a = cJSON_CreateArray();
    for (size_t r = 0; a && r < b->n_table; r++) {
        const double(*mm)[2] = q == 0 ? b->table[r].k : q == 1 ? b->table[r].c : b->table[r].m;
        cJSON *v = cJSON_CreateNumber(mm[i][j]);
        if (!v || !cJSON_AddItemToArray(a, v)) {
            cJSON_Delete(v);
            cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

static int add_item(cJSON *o, const char *k, cJSON *v)
{
    if (!v || !cJSON_AddItemToObject(o, k, v)) {
        cJSON_Delete(v);
        return 0;
    }
    return 1;
}

static cJSON *null_or(double v)
{
    return v > 0 ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

/* One ShaftElement per element of the mesh, with the section at its middle; 0 when out of
 * memory. */
static int export_shaft(cJSON *doc, const core_unit *u, const core_model *model)
{
    size_t nn = core_model_n_nodes(model);
    int timo = u->theory == CORE_THEORY_TIMOSHENKO;
    int ok = 1;
    for (size_t i = 0; ok && i + 1 < nn; i++) {
        double z0 = core_model_node_z(model, i), z1 = core_model_node_z(model, i + 1);
        double mid = 0.5 * (z0 + z1), acc = 0;
        const core_section *s = &u->sections[0];
        for (size_t k = 0; k < u->n_sections; k++) {
            s = &u->sections[k];
            if (mid < acc + s->length)
                break;
            acc += s->length;
        }
        char key[96], tag[64], mname[64];
        snprintf(tag, sizeof tag, "ShaftElement %zu", i);
        snprintf(key, sizeof key, "ShaftElement_%s", tag);
        snprintf(mname, sizeof mname, "E %.6g rho %.6g", s->E, s->rho);
        cJSON *o = cJSON_AddObjectToObject(doc, key);
        cJSON *mat = o ? cJSON_AddObjectToObject(o, "material") : NULL;
        ok = mat && cJSON_AddNumberToObject(o, "L", z1 - z0) &&
             cJSON_AddNumberToObject(o, "idl", s->inner_diameter) &&
             cJSON_AddNumberToObject(o, "odl", s->outer_diameter) &&
             cJSON_AddNumberToObject(o, "idr", s->inner_diameter) &&
             cJSON_AddNumberToObject(o, "odr", s->outer_diameter) &&
             cJSON_AddStringToObject(mat, "name", mname) &&
             cJSON_AddNumberToObject(mat, "rho", s->rho) &&
             cJSON_AddNumberToObject(mat, "E", s->E) && cJSON_AddNumberToObject(mat, "G_s", s->G) &&
             cJSON_AddNumberToObject(o, "n", (double)i) &&
             cJSON_AddNumberToObject(o, "axial_force", 0) &&
             cJSON_AddNumberToObject(o, "torque", 0) &&
             cJSON_AddBoolToObject(o, "shear_effects", timo) &&
             cJSON_AddBoolToObject(o, "rotary_inertia", 1) &&
             cJSON_AddBoolToObject(o, "gyroscopic", 1) &&
             cJSON_AddStringToObject(o, "shear_method_calc", "cowper") &&
             cJSON_AddStringToObject(o, "tag", tag) &&
             cJSON_AddNumberToObject(o, "alpha", u->damping_mass) &&
             cJSON_AddNumberToObject(o, "beta", u->damping_stiffness);
    }
    return ok;
}

/* One DiskElement per rigid body (unbalance: a warning); 0 when out of memory. */
static int export_bodies(rctx *c, cJSON *doc, const core_unit *u, const core_model *model)
{
    int ok = 1;
    for (size_t b = 0; ok && b < u->n_bodies; b++) {
        const core_rigid_body *rb = &u->bodies[b];
        char key[96], tag[64], p[API_PTR_MAX];
        snprintf(tag, sizeof tag, "%s", rb->name[0] ? rb->name : "Disk");
        if (!rb->name[0])
            snprintf(tag, sizeof tag, "Disk %zu", b);
        snprintf(key, sizeof key, "DiskElement_%s", tag);
        cJSON *o = cJSON_AddObjectToObject(doc, key);
        ok = o && cJSON_AddNumberToObject(o, "n", (double)core_model_body_node(model, b)) &&
             cJSON_AddNumberToObject(o, "m", rb->mass) &&
             cJSON_AddNumberToObject(o, "Id", rb->jt) && cJSON_AddNumberToObject(o, "Ip", rb->jp) &&
             cJSON_AddStringToObject(o, "tag", tag) &&
             cJSON_AddNumberToObject(o, "scale_factor", 1);
        snprintf(p, sizeof p, "/rigid_bodies/%zu/unbalance", b);
        if (rb->unb_eccentricity > 0)
            api_ross_warn(c, p, "ROSS rotors carry no unbalance: not exported");
    }
    return ok;
}

/* One BearingElement per bearing with typed coefficients (a geometry bearing without them, a
 * support: warnings); 0 when out of memory. */
static int export_bearings(rctx *c, cJSON *doc, const api_unit *au, const core_model *model)
{
    const core_unit *u = api_unit_core(au);
    int ok = 1;
    for (size_t b = 0; ok && b < u->n_bearings; b++) {
        const core_bearing *br = &u->bearings[b];
        char key[96], tag[64], p[API_PTR_MAX];
        snprintf(tag, sizeof tag, "%s", br->name);
        if (!br->name[0])
            snprintf(tag, sizeof tag, "Bearing %zu", b);
        snprintf(key, sizeof key, "BearingElement_%s", tag);
        snprintf(p, sizeof p, "/bearings/%zu", b);
        if (br->geometry && !api_unit_bearing_typed(au, b)) {
            api_ross_warn(c, p,
                          "a bearing computed from its geometry has no fixed coefficients: not "
                          "exported (export its bearing_coefficients result as a speed_table)");
            continue;
        }
        if (br->geometry)
            api_ross_warn(c, p, "the typed coefficients beside the geometry were exported");
        if (br->has_support)
            api_ross_warn(c, p, "the bearing support is not exported: the bearing acts to ground");
        cJSON *o = cJSON_AddObjectToObject(doc, key);
        ok = o && cJSON_AddNumberToObject(o, "n", (double)core_model_bearing_node(model, b)) &&
             cJSON_AddNullToObject(o, "n_link");
        for (int q = 0; ok && q < 3; q++)
            for (int i = 0; ok && i < 2; i++)
                for (int j = 0; ok && j < 2; j++)
                    ok =
                        add_item(o, api_ross_coef_keys[4 * q + 2 * i + j], coef_value(br, q, i, j));
        if (ok && br->n_table) {
            cJSON *f = cJSON_AddArrayToObject(o, "frequency");
            for (size_t r = 0; ok && f && r < br->n_table; r++)
                ok = cJSON_AddItemToArray(f, cJSON_CreateNumber(br->table[r].omega));
            ok = ok && f;
        } else if (ok) {
            ok = cJSON_AddNullToObject(o, "frequency") != NULL;
        }
        ok = ok && cJSON_AddStringToObject(o, "tag", tag) &&
             cJSON_AddNumberToObject(o, "scale_factor", 1);
    }
    return ok;
}

core_code api_ross_export(
    const char *unit, size_t len, char **ross_json, char **warnings_json, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    *ross_json = *warnings_json = NULL;
    api_unit *au = NULL;
    core_model *model = NULL;
    core_code rc = api_unit_parse(unit, len, &au, rep);
    if (rc != CORE_OK)
        return rc;
    core_err e;
    core_err_clear(&e);
    rctx c = {rep, cJSON_CreateArray(), "unit", 0};
    cJSON *doc = cJSON_CreateObject();
    rc = core_model_create(api_unit_core(au), &model, &e);
    if (rc != CORE_OK) {
        api_report_add(rep, rc, "", "%s", e.detail);
        goto out;
    }
    if (!c.warn || !doc)
        goto oom;
    const core_unit *u = api_unit_core(au);
    int ok = cJSON_AddStringToObject(doc, "_note",
                                     "Written by hydrorotor export ross from a hydrorotor unit; "
                                     "node 0 is the unit's top (z = 0).") != NULL &&
             cJSON_AddStringToObject(doc, "ross_version", ROSS_VERSION) != NULL;
    double lo, hi, runaway;
    api_unit_design_speeds(au, &lo, &hi, &runaway);
    cJSON *par = cJSON_AddObjectToObject(doc, "parameters");
    ok = ok && par && add_item(par, "min_w", null_or(api_rpm_to_rad_s(lo))) &&
         add_item(par, "max_w", null_or(api_rpm_to_rad_s(hi))) &&
         add_item(par, "rated_w", null_or(u->rated_speed));
    if (runaway > 0)
        api_ross_warn(&c, "/runaway_speed_rpm", "ROSS has no runaway speed: not exported");
    if (u->damping_mass != 0 || u->damping_stiffness != 0)
        api_ross_warn(
            &c, "/damping",
            "proportional damping written as every shaft element's alpha, beta: ROSS applies it "
            "to the shaft only, hydrorotor to the whole structure");
    ok = ok && export_shaft(doc, u, model);
    ok = ok && export_bodies(&c, doc, u, model);
    ok = ok && export_bearings(&c, doc, au, model);
    if (ok && u->has_generator)
        api_ross_warn(&c, "/generator",
                      "the magnetic pull has no ROSS element: not exported (the rotor's "
                      "mass is the rigid bodies')");
    if (ok && u->has_turbine)
        api_ross_warn(&c, "/turbine", "the runner's rub model has no ROSS element: not exported");
    if (!ok || c.oom)
        goto oom;
    rc = api_ross_take_both(doc, ross_json, c.warn, warnings_json, rep);
    doc = c.warn = NULL;
    goto out;
oom:
    api_report_init(rep);
    rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
out:
    if (rc != CORE_OK) {
        api_free(*ross_json);
        *ross_json = NULL;
    }
    cJSON_Delete(c.warn);
    cJSON_Delete(doc);
    core_model_destroy(model);
    api_unit_destroy(au);
    return rc;
}

core_code api_ross_merge_warnings(char **warnings, const char *more)
{
    cJSON *a = cJSON_Parse(*warnings ? *warnings : "[]"), *b = cJSON_Parse(more);
    if (!cJSON_IsArray(a) || !cJSON_IsArray(b)) {
        cJSON_Delete(a);
        cJSON_Delete(b);
        return CORE_E_NOMEM;
    }
    while (b->child) {
        cJSON *e = cJSON_DetachItemViaPointer(b, b->child);
        cJSON_AddItemToArray(a, e);
    }
    cJSON_Delete(b);
    char *out = NULL;
    if (api_json_print_take(a, &out, "warnings", NULL) != CORE_OK)
        return CORE_E_NOMEM;
    api_free(*warnings);
    *warnings = out;
    return CORE_OK;
}
