/* core/contact.c — discharge-ring contact with Coulomb friction (see core/contact.h). */
#include "core/contact.h"

#include <math.h>
#include <string.h>

core_code core_contact_from_turbine(const core_turbine *t,
                                    double slip_scale,
                                    core_contact *out,
                                    core_err *err)
{
    memset(out, 0, sizeof *out);
    if (slip_scale < 0)
        slip_scale = CORE_CONTACT_SLIP_SCALE_DEFAULT;
    if (!(t->clearance > 0) || !isfinite(t->clearance))
        return core_err_set(err, CORE_E_INVALID, "turbine.clearance",
                            "the turbine clearance must be positive and finite");
    if (!(t->contact_stiffness >= 0) || !isfinite(t->contact_stiffness))
        return core_err_set(err, CORE_E_INVALID, "turbine.contact_stiffness",
                            "the contact stiffness must be >= 0 and finite");
    if (!(t->friction >= 0) || !isfinite(t->friction))
        return core_err_set(err, CORE_E_INVALID, "turbine.friction",
                            "the friction coefficient must be >= 0 and finite");
    if (!(t->radius >= 0) || !isfinite(t->radius))
        return core_err_set(err, CORE_E_INVALID, "turbine.radius",
                            "the runner radius must be >= 0 and finite");
    if (!(slip_scale >= 0) || !isfinite(slip_scale))
        return core_err_set(err, CORE_E_INVALID, "slip_scale",
                            "the slip scale must be >= 0 and finite");
    out->radius = t->radius;
    out->clearance = t->clearance;
    out->stiffness = t->contact_stiffness;
    out->friction = t->friction;
    out->slip_scale = slip_scale;
    return CORE_OK;
}

double core_contact_sign(double v, double vs)
{
    if (vs > 0)
        return v / sqrt(v * v + vs * vs);
    return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
}

void core_contact_force(const core_contact *c,
                        double omega,
                        double x,
                        double y,
                        double vx,
                        double vy,
                        core_contact_force_out *out)
{
    double r = hypot(x, y);
    out->r = r;
    out->whirl = x * vy - y * vx;
    out->vc = c->radius * omega + (r > 0 ? out->whirl / r : 0.0);
    if (!(r >= c->clearance)) {
        out->fx = out->fy = out->normal = out->magnitude = 0.0;
        out->in_contact = 0;
        return;
    }
    double s = core_contact_sign(out->vc, c->slip_scale);
    double a = c->stiffness * (1.0 - c->clearance / r);
    out->fx = -a * (x - c->friction * y * s);
    out->fy = -a * (y + c->friction * x * s);
    out->normal = c->stiffness * (r - c->clearance);
    out->magnitude = hypot(out->fx, out->fy);
    out->in_contact = 1;
}
