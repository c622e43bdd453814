/* core/linearize.c — linearization of the nonlinear magnetic pull about the stationary point
 * (see core/linearize.h). */
#include "core/linearize.h"

#include <math.h>
#include <string.h>

#include "core/const.h"
#include "core/mem.h"
#include "core/ump.h"
#include "core/ump_nl.h"

struct core_linearized {
    const core_model *base;
    core_static_params par;
    core_model *model; /* made by core_model_create_km with this object as its context */
};

core_code core_linearize_pull(const core_model *base,
                              double omega,
                              const core_static_params *par,
                              double jac[16],
                              core_err *err)
{
    const core_unit *u = core_model_unit(base);
    if (!u->has_generator || u->generator.model == CORE_UMP_NONE)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "The unit has no magnetic pull to linearize.");
    if (u->generator.model == CORE_UMP_LINEAR) {
        core_model_ump_linear(base, jac);
        return CORE_OK;
    }
    core_code rc = CORE_OK;
    core_static_ws *ws = core_static_ws_create(base, err);
    core_static_result *res = ws ? core_static_result_create(base, 1, err) : NULL;
    if (!ws || !res) {
        rc = err && err->code ? err->code : CORE_E_NOMEM;
        goto out;
    }
    /* the stationary point alone (core_static_solve's q bit for bit): J needs only q, and the
     * eigen-analysis of the linearization would cost a solve per assembly (issue 12) */
    rc = core_static_solve_point(base, omega, NULL, par, ws, NULL, NULL, res, err);
    if (rc != CORE_OK)
        goto out;
    if (!res->found) {
        rc =
            core_err_set(err, CORE_E_NOCONV, "stationary point",
                         "There is no stationary point at %.6g rpm: the magnetic pull draws the "
                         "rotor onto the stator (fold at load factor %.6g, air-gap eccentricity "
                         "%.4g of the air gap at the hub), so the unit cannot be linearized there.",
                         omega * 30.0 / CORE_PI, res->load_factor, res->ecc_hub);
        goto out;
    }
    /* J from the pull itself at the air-gap state of the stationary point (load factor 1). */
    core_ump_nl nl;
    core_ump_nl_params p;
    core_ump_nl_params_from_generator(&u->generator, &p);
    rc = core_ump_nl_init(&nl, &p, err);
    if (rc != CORE_OK)
        goto out;
    size_t h = core_dof(core_model_generator_node(base), CORE_DOF_X);
    double s[4] = {res->q[h] + u->generator.stator_ecc_x, res->q[h + 1] + u->generator.stator_ecc_y,
                   res->q[h + 2], res->q[h + 3]};
    double f[4];
    rc = core_ump_nl_force(&nl, s, f, jac, NULL, err);
out:
    core_static_result_destroy(res);
    core_static_ws_destroy(ws);
    return rc;
}

/* core_model_km_fn of the wrapped model: reentrant (every call has its own workspace). */
static core_code km_at(void *ctx, double omega, double km[16], core_err *err)
{
    const core_linearized *lin = ctx;
    return core_linearize_pull(lin->base, omega, &lin->par, km, err);
}

core_code core_linearized_create(const core_model *base,
                                 const core_static_params *par,
                                 core_linearized **out,
                                 core_err *err)
{
    if (!out)
        return core_err_set(err, CORE_E_INVALID, __func__, "No output pointer.");
    *out = NULL;
    const core_unit *u = base ? core_model_unit(base) : NULL;
    if (!u || !u->has_generator || u->generator.model != CORE_UMP_NONLINEAR)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "Only a unit with a nonlinear magnetic pull is linearized.");
    core_linearized *lin = core_calloc(1, sizeof *lin);
    if (!lin)
        return core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    lin->base = base;
    if (par)
        lin->par = *par;
    else
        core_static_params_default(&lin->par);
    core_code rc = core_model_create_km(u, km_at, lin, &lin->model, err);
    if (rc != CORE_OK) {
        core_linearized_destroy(lin);
        return rc;
    }
    *out = lin;
    return CORE_OK;
}

void core_linearized_destroy(core_linearized *lin)
{
    if (!lin)
        return;
    core_model_destroy(lin->model);
    core_free(lin);
}

const core_model *core_linearized_model(const core_linearized *lin)
{
    return lin->model;
}
