/* core/mass.c — mass properties of a rotor (core/mass.h). */
#include "core/mass.h"

#include <math.h>

#include "core/const.h"

double core_mass_section(const core_unit *u, size_t i, double *z0, double *z1)
{
    double z = 0.0;
    for (size_t k = 0; k < i; k++)
        z += u->sections[k].length;
    const core_section *s = &u->sections[i];
    *z0 = z;
    *z1 = z + s->length;
    double D = s->outer_diameter, d = s->inner_diameter;
    return s->rho * CORE_PI * (D * D - d * d) / 4.0 * s->length;
}

core_code core_mass_properties(const core_unit *u, core_mass_props *out, core_err *err)
{
    static const char fn[] = "core_mass_properties";
    if (!u || !out || (u->n_sections && !u->sections) || (u->n_bodies && !u->bodies))
        return core_err_set(err, CORE_E_INVALID, fn, "No unit.");
    double m = 0, ms = 0, mb = 0, mz = 0, jp = 0;
    /* first pass: masses and first moments (the CG), polar moments */
    for (size_t i = 0; i < u->n_sections; i++) {
        double z0, z1, mi = core_mass_section(u, i, &z0, &z1);
        const core_section *s = &u->sections[i];
        double D = s->outer_diameter, d = s->inner_diameter;
        ms += mi;
        mz += mi * 0.5 * (z0 + z1);
        jp += mi * (D * D + d * d) / 8.0;
    }
    for (size_t i = 0; i < u->n_bodies; i++) {
        const core_rigid_body *b = &u->bodies[i];
        mb += b->mass;
        mz += b->mass * b->z;
        jp += b->jp;
    }
    m = ms + mb;
    if (!isfinite(m) || !isfinite(mz) || !isfinite(jp))
        return core_err_set(err, CORE_E_NONFINITE, fn, "A mass property is not finite.");
    if (!(m > 0))
        return core_err_set(err, CORE_E_INVALID, fn, "The rotor has no mass.");
    double zc = mz / m, jt = 0;
    /* second pass: transverse moments about the CG (parallel axes) */
    for (size_t i = 0; i < u->n_sections; i++) {
        double z0, z1, mi = core_mass_section(u, i, &z0, &z1);
        const core_section *s = &u->sections[i];
        double D = s->outer_diameter, d = s->inner_diameter, L = s->length;
        double a = 0.5 * (z0 + z1) - zc;
        jt += mi * ((D * D + d * d) / 16.0 + L * L / 12.0) + mi * a * a;
    }
    for (size_t i = 0; i < u->n_bodies; i++) {
        const core_rigid_body *b = &u->bodies[i];
        double a = b->z - zc;
        jt += b->jt + b->mass * a * a;
    }
    out->mass = m;
    out->shaft_mass = ms;
    out->body_mass = mb;
    out->weight = m * CORE_G0;
    out->z_cg = zc;
    out->jp = jp;
    out->jt_cg = jt;
    return CORE_OK;
}
