/* api/analysis/design/mass_properties.c — "mass_properties": the rotor's mass, weight, centre
 * of gravity and moments of inertia (core/mass.h), with the mass of every shaft section and
 * rigid body — what a designer checks first against the drawing, and the weight the thrust
 * bearing carries. Request: {"type": "mass_properties"} (no other member). One chunk.
 *
 * Result:
 *   {"mass", "shaft_mass", "body_mass" (kg), "weight" (N, standard gravity),
 *    "center_of_gravity_z" (m, from the shaft top), "polar_moment" (kg m^2),
 *    "transverse_moment_cg" (kg m^2, about a transverse axis through the centre of gravity),
 *    "sections": [{"index", "z_from", "z_to", "mass"}],
 *    "rigid_bodies": [{"name", "z", "mass", "polar_moment", "transverse_moment"}]}
 * Plot "mass-distribution" (api/plot/mass.c). */
#include <stdio.h>

#include "api/analysis/design/design.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/result.h"
#include "core/mass.h"
#include "core/mem.h"

typedef struct mass_state {
    const api_unit *unit;
    core_mass_props p;
    int done;
} mass_state;

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    static const char *const members[] = {"type"};
    if (api_json_check_members(env->request, "", members, 1, rep))
        return rep->code;
    mass_state *s = core_calloc(1, sizeof *s);
    if (!s)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    s->unit = env->unit;
    *state = s;
    return CORE_OK;
}

static core_code
run_chunk(void *p, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    mass_state *s = p;
    (void)n_chunks;
    if (k != 0)
        return CORE_OK;
    core_code rc = core_mass_properties(api_unit_core(s->unit), &s->p, err);
    s->done = rc == CORE_OK;
    if (rc == CORE_OK && progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return rc;
}

static core_code finish(void *p, cJSON **out, core_err *err)
{
    mass_state *s = p;
    *out = NULL;
    if (!s->done)
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                            "the mass properties have not been computed");
    const core_unit *u = api_unit_core(s->unit);
    api_jb b = {CORE_OK, err, "the mass properties"};
    cJSON *root = cJSON_CreateObject();
    api_jb_num(&b, root, "mass", s->p.mass);
    api_jb_num(&b, root, "shaft_mass", s->p.shaft_mass);
    api_jb_num(&b, root, "body_mass", s->p.body_mass);
    api_jb_num(&b, root, "weight", s->p.weight);
    api_jb_num(&b, root, "center_of_gravity_z", s->p.z_cg);
    api_jb_num(&b, root, "polar_moment", s->p.jp);
    api_jb_num(&b, root, "transverse_moment_cg", s->p.jt_cg);
    cJSON *sa = api_jb_arr(&b, root, "sections");
    for (size_t i = 0; i < u->n_sections; i++) {
        double z0, z1, m = core_mass_section(u, i, &z0, &z1);
        snprintf(b.ctx, sizeof b.ctx, "section %zu", i + 1);
        cJSON *o = api_jb_push_obj(&b, sa);
        api_jb_num(&b, o, "index", (double)i);
        api_jb_num(&b, o, "z_from", z0);
        api_jb_num(&b, o, "z_to", z1);
        api_jb_num(&b, o, "mass", m);
    }
    cJSON *ba = api_jb_arr(&b, root, "rigid_bodies");
    for (size_t i = 0; i < u->n_bodies; i++) {
        const core_rigid_body *rb = &u->bodies[i];
        char name[64];
        api_component_name(name, sizeof name, rb->name, "rigid body", i);
        snprintf(b.ctx, sizeof b.ctx, "%s", name);
        cJSON *o = api_jb_push_obj(&b, ba);
        api_jb_str(&b, o, "name", name);
        api_jb_num(&b, o, "z", rb->z);
        api_jb_num(&b, o, "mass", rb->mass);
        api_jb_num(&b, o, "polar_moment", rb->jp);
        api_jb_num(&b, o, "transverse_moment", rb->jt);
    }
    return api_jb_take(&b, root, out);
}

static void destroy(void *p)
{
    core_free(p);
}

/* Not a common-request row: it reads no speeds, modes or bearings. */
const api_analysis_ops api_mass_properties_ops = {NULL,   create,  NULL, run_chunk,
                                                  finish, destroy, NULL, NULL};
