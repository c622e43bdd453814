/* core/fe.c — mesh, assembly and the public model API of core/fe.h (MODEL §1-2, §4-5). */
#include "core/fe.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/fe_int.h"
#include "core/mem.h"
#include "core/ump.h"

/* Nodes closer than this (m) are one node; a component within it of the shaft's ends is on
 * the shaft. */
#define MERGE_TOL 1e-9

struct core_model {
    core_unit unit; /* copy; its arrays point at the model's own copies below */
    core_section *sections;
    core_rigid_body *bodies;
    core_bearing *bearings;
    core_bearing_coef *tables; /* every bearing's speed_table, back to back */
    size_t n_nodes;
    double *z;     /* n_nodes node positions, ascending, m */
    double length; /* m */
    double *ke;    /* (n_nodes - 1) element stiffness matrices, 64 each */
    double *me;    /* element mass */
    double *ge;    /* element gyroscopic */
    size_t *body_node;
    size_t *bearing_node;
    size_t *support_dof; /* per bearing: first DOF of its support, (size_t)-1 without */
    size_t n_supports;
    size_t gen_node;        /* (size_t)-1 without a generator */
    size_t turb_node;       /* (size_t)-1 without a turbine */
    double km[16];          /* linear K_M on the hub DOFs (zero unless model == LINEAR) */
    core_model_km_fn km_fn; /* core_model_create_km: K_M(omega) replaces km (NULL otherwise) */
    void *km_ctx;
    size_t *band_pos; /* per DOF: its row in band order (core_model_band_order) */
    size_t band_kd;   /* half-bandwidth of every assembled matrix in band order */
};

static int finite_all(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static int coef_finite(const core_bearing_coef *c)
{
    return finite_all(&c->k[0][0], 4) && finite_all(&c->c[0][0], 4) && finite_all(&c->m[0][0], 4);
}

/* A printable name for component i of a kind ("bearing 2" when the name is empty). */
static const char *component_name(const char *name, const char *kind, size_t i, char *buf, size_t n)
{
    if (name[0] != '\0' && memchr(name, '\0', CORE_NAME_MAX))
        return name;
    size_t len = strlen(kind);
    if (len + 24 > n)
        return kind;
    memcpy(buf, kind, len);
    /* Decimal index, written by hand to keep <stdio.h> out of the numerics. */
    char digits[24];
    size_t nd = 0;
    do {
        digits[nd++] = (char)('0' + i % 10);
        i /= 10;
    } while (i && nd < sizeof digits);
    buf[len++] = ' ';
    while (nd)
        buf[len++] = digits[--nd];
    buf[len] = '\0';
    return buf;
}

/* rc, with the part of the unit it is about recorded in err (core/err.h: callers map it without
 * reading the prose). */
static core_code at(core_code rc, core_err *err, core_part part, size_t index, int at_z)
{
    core_err_at(err, part, index, at_z);
    return rc;
}

static core_code check_z(double z, double length, const char *name, core_err *err)
{
    if (!isfinite(z))
        return core_err_set(err, CORE_E_INVALID, name, "The position z is not a finite number.");
    if (z < 0.0 || z > length + MERGE_TOL)
        return core_err_set(err, CORE_E_INVALID, name,
                            "The position z = %g m lies off the shaft [0, %g] m.", z, length);
    return CORE_OK;
}

static core_code validate(const core_unit *u, double *length, core_err *err)
{
    char buf[CORE_NAME_MAX + 24];
    if (u->n_sections == 0 || !u->sections)
        return at(core_err_set(err, CORE_E_INVALID, "sections", "The shaft has no sections."), err,
                  CORE_PART_SECTIONS, 0, 0);
    if ((u->n_bodies && !u->bodies) || (u->n_bearings && !u->bearings))
        return core_err_set(err, CORE_E_INVALID, __func__, "A component array is missing.");
    if (!isfinite(u->damping_mass) || !isfinite(u->damping_stiffness) || !isfinite(u->rated_speed))
        return at(core_err_set(err, CORE_E_INVALID, "damping",
                               "Damping factors and rated speed must be finite."),
                  err, CORE_PART_DAMPING, 0, 0);
    if (u->theory != CORE_THEORY_TIMOSHENKO && u->theory != CORE_THEORY_EULER_BERNOULLI)
        return at(core_err_set(err, CORE_E_INVALID, "theory", "Unknown beam theory."), err,
                  CORE_PART_THEORY, 0, 0);
    if (u->shaft_mass != CORE_MASS_CONSISTENT && u->shaft_mass != CORE_MASS_LUMPED)
        return core_err_set(err, CORE_E_INVALID, "mass", "Unknown shaft mass model.");
    double len = 0.0;
    size_t n_elem = 0;
    for (size_t i = 0; i < u->n_sections; i++) {
        const core_section *s = &u->sections[i];
        const char *nm = component_name("", "section", i, buf, sizeof buf);
        double v[6] = {s->length, s->outer_diameter, s->inner_diameter, s->E, s->G, s->rho};
        if (!finite_all(v, 6))
            return at(core_err_set(err, CORE_E_INVALID, nm, "A section property is not finite."),
                      err, CORE_PART_SECTION, i, 0);
        if (!(s->length > 0.0) || !(s->outer_diameter > 0.0) || !(s->inner_diameter >= 0.0) ||
            !(s->inner_diameter < s->outer_diameter) || !(s->E > 0.0) || !(s->G > 0.0) ||
            !(s->rho >= 0.0))
            return at(core_err_set(err, CORE_E_INVALID, nm,
                                   "Section needs length, OD, E, G > 0, 0 <= ID < OD, rho >= 0."),
                      err, CORE_PART_SECTION, i, 0);
        if (s->elements == 0)
            return at(core_err_set(err, CORE_E_INVALID, nm, "A section needs at least 1 element."),
                      err, CORE_PART_SECTION, i, 0);
        if (s->elements > CORE_MAX_NODES || n_elem + s->elements >= CORE_MAX_NODES)
            return at(
                core_err_set(err, CORE_E_LIMIT, nm, "The mesh exceeds %d nodes.", CORE_MAX_NODES),
                err, CORE_PART_SECTION, i, 0);
        n_elem += s->elements;
        len += s->length;
    }
    for (size_t i = 0; i < u->n_bodies; i++) {
        const core_rigid_body *b = &u->bodies[i];
        const char *nm = component_name(b->name, "body", i, buf, sizeof buf);
        double v[5] = {b->mass, b->jp, b->jt, b->unb_eccentricity, b->unb_phase};
        if (!finite_all(v, 5))
            return at(core_err_set(err, CORE_E_INVALID, nm, "A rigid-body property is not finite."),
                      err, CORE_PART_BODY, i, 0);
        if (b->mass < 0.0 || b->jp < 0.0 || b->jt < 0.0 || b->unb_eccentricity < 0.0)
            return at(core_err_set(err, CORE_E_INVALID, nm,
                                   "Mass, inertias and eccentricity must be >= 0."),
                      err, CORE_PART_BODY, i, 0);
        core_code rc = check_z(b->z, len, nm, err);
        if (rc)
            return at(rc, err, CORE_PART_BODY, i, 1);
    }
    for (size_t i = 0; i < u->n_bearings; i++) {
        const core_bearing *b = &u->bearings[i];
        const char *nm = component_name(b->name, "bearing", i, buf, sizeof buf);
        core_code rc = check_z(b->z, len, nm, err);
        if (rc)
            return at(rc, err, CORE_PART_BEARING, i, 1);
        if (b->n_table == 0 && !coef_finite(&b->coef))
            return at(core_err_set(err, CORE_E_INVALID, nm, "A bearing coefficient is not finite."),
                      err, CORE_PART_BEARING, i, 0);
        if (b->n_table && !b->table)
            return at(core_err_set(err, CORE_E_INVALID, nm, "The speed table is missing."), err,
                      CORE_PART_BEARING, i, 0);
        if (b->has_support) {
            if (!finite_all(&b->support_k[0][0], 4) || !finite_all(&b->support_c[0][0], 4) ||
                !isfinite(b->support_m))
                return at(core_err_set(err, CORE_E_INVALID, nm,
                                       "A bearing-support coefficient is not finite."),
                          err, CORE_PART_BEARING, i, 0);
            /* without stiffness to ground the support (and the rotor on it) would float */
            if (!(b->support_k[0][0] > 0.0) || !(b->support_k[1][1] > 0.0) ||
                !(b->support_m >= 0.0))
                return at(core_err_set(err, CORE_E_INVALID, nm,
                                       "A bearing support needs kxx, kyy > 0 and a mass >= 0."),
                          err, CORE_PART_BEARING, i, 0);
        }
        for (size_t r = 0; r < b->n_table; r++) {
            if (!coef_finite(&b->table[r]) || !isfinite(b->table[r].omega))
                return at(core_err_set(err, CORE_E_INVALID, nm,
                                       "Speed-table row %zu has a non-finite value.", r),
                          err, CORE_PART_BEARING, i, 0);
            if (r > 0 && !(b->table[r].omega > b->table[r - 1].omega))
                return at(core_err_set(err, CORE_E_INVALID, nm,
                                       "Speed-table speeds must be strictly ascending."),
                          err, CORE_PART_BEARING, i, 0);
        }
    }
    if (u->has_generator) {
        const core_generator *g = &u->generator;
        double v[8] = {g->hub_z,    g->rim_height,   g->rim_offset,   g->air_gap,
                       g->k_radial, g->k_tangential, g->stator_ecc_x, g->stator_ecc_y};
        if (!finite_all(v, 8))
            return at(core_err_set(err, CORE_E_INVALID, "generator",
                                   "A generator property is not finite."),
                      err, CORE_PART_GENERATOR, 0, 0);
        if (g->rim_height < 0.0 || g->air_gap < 0.0 ||
            (g->model == CORE_UMP_NONLINEAR && !(g->air_gap > 0.0)))
            return at(core_err_set(err, CORE_E_INVALID, "generator",
                                   "Rim height must be >= 0 and the air gap > 0."),
                      err, CORE_PART_GENERATOR, 0, 0);
        if (g->model != CORE_UMP_NONE && g->model != CORE_UMP_LINEAR &&
            g->model != CORE_UMP_NONLINEAR)
            return at(core_err_set(err, CORE_E_INVALID, "generator", "Unknown pull model."), err,
                      CORE_PART_GENERATOR, 0, 0);
        core_code rc = check_z(g->hub_z, len, "generator", err);
        if (rc)
            return at(rc, err, CORE_PART_GENERATOR, 0, 1);
    }
    if (u->has_turbine) {
        const core_turbine *t = &u->turbine;
        double v[7] = {t->z,        t->radius,     t->clearance, t->contact_stiffness,
                       t->friction, t->lateral_fx, t->lateral_fy};
        if (!finite_all(v, 7))
            return at(
                core_err_set(err, CORE_E_INVALID, "turbine", "A turbine property is not finite."),
                err, CORE_PART_TURBINE, 0, 0);
        core_code rc = check_z(t->z, len, "turbine", err);
        if (rc)
            return at(rc, err, CORE_PART_TURBINE, 0, 1);
    }
    *length = len;
    return CORE_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Index of the node nearest z (z within the mesh). */
static size_t nearest_node(const double *z, size_t n, double zq)
{
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (z[mid] <= zq)
            lo = mid;
        else
            hi = mid;
    }
    return fabs(z[hi] - zq) < fabs(zq - z[lo]) ? hi : lo;
}

/* Copy the unit's arrays into the model so the caller may free its description. */
static core_code copy_unit(core_model *m, const core_unit *u, core_err *err)
{
    m->unit = *u;
    size_t n_rows = 0;
    for (size_t i = 0; i < u->n_bearings; i++)
        n_rows += u->bearings[i].n_table;
    m->sections = core_malloc(u->n_sections * sizeof *m->sections);
    m->bodies = core_malloc(u->n_bodies * sizeof *m->bodies);
    m->bearings = core_malloc(u->n_bearings * sizeof *m->bearings);
    m->tables = core_malloc(n_rows * sizeof *m->tables);
    if (!m->sections || !m->bodies || !m->bearings || !m->tables)
        return core_err_set(err, CORE_E_NOMEM, "core_model_create", "Out of memory.");
    memcpy(m->sections, u->sections, u->n_sections * sizeof *m->sections);
    if (u->n_bodies)
        memcpy(m->bodies, u->bodies, u->n_bodies * sizeof *m->bodies);
    size_t row = 0;
    for (size_t i = 0; i < u->n_bearings; i++) {
        m->bearings[i] = u->bearings[i];
        if (u->bearings[i].n_table) {
            memcpy(m->tables + row, u->bearings[i].table,
                   u->bearings[i].n_table * sizeof *m->tables);
            m->bearings[i].table = m->tables + row;
            row += u->bearings[i].n_table;
        } else {
            m->bearings[i].table = NULL;
        }
    }
    m->unit.sections = m->sections;
    m->unit.bodies = m->bodies;
    m->unit.bearings = m->bearings;
    return CORE_OK;
}

/* Band order (issue 12): node by node, each node's four DOFs followed by the two DOFs of every
 * bearing support on that node (bearing order). A shaft element couples two consecutive
 * nodes' blocks, a bearing its journal and its support, the magnetic pull the hub's own block,
 * so every assembled matrix is banded with the half-bandwidth found here. */
static core_code band_order(core_model *m, core_err *err)
{
    size_t n_dof = m->n_nodes * CORE_DOF_PER_NODE + 2 * m->n_supports;
    m->band_pos = core_malloc(n_dof * sizeof *m->band_pos);
    size_t *first = core_malloc(m->n_nodes * sizeof *first); /* band row of node's x */
    if (!m->band_pos || !first) {
        core_free(first);
        return core_err_set(err, CORE_E_NOMEM, "core_model_create", "Out of memory.");
    }
    size_t row = 0;
    for (size_t k = 0; k < m->n_nodes; k++) {
        first[k] = row;
        for (int d = 0; d < CORE_DOF_PER_NODE; d++)
            m->band_pos[core_dof(k, d)] = row++;
        for (size_t b = 0; b < m->unit.n_bearings; b++)
            if (m->bearing_node[b] == k && m->support_dof[b] != (size_t)-1) {
                m->band_pos[m->support_dof[b]] = row++;
                m->band_pos[m->support_dof[b] + 1] = row++;
            }
    }
    size_t kd = CORE_DOF_PER_NODE - 1; /* a node's own block */
    for (size_t k = 0; k + 1 < m->n_nodes; k++) {
        size_t w = m->band_pos[core_dof(k + 1, CORE_DOF_RY)] - first[k];
        if (w > kd)
            kd = w;
    }
    for (size_t b = 0; b < m->unit.n_bearings; b++)
        if (m->support_dof[b] != (size_t)-1) {
            size_t w = m->band_pos[m->support_dof[b] + 1] - first[m->bearing_node[b]];
            if (w > kd)
                kd = w;
        }
    m->band_kd = kd;
    core_free(first);
    return CORE_OK;
}

static core_code build_mesh(core_model *m, core_err *err)
{
    const core_unit *u = &m->unit;
    size_t n_cand = 1 + (size_t)(u->has_generator != 0) + (size_t)(u->has_turbine != 0) +
                    u->n_bodies + u->n_bearings;
    for (size_t i = 0; i < u->n_sections; i++)
        n_cand += u->sections[i].elements;
    double *cand = core_malloc(n_cand * sizeof *cand);
    if (!cand)
        return core_err_set(err, CORE_E_NOMEM, "core_model_create", "Out of memory.");
    core_code rc = CORE_OK;
    size_t k = 0;
    double start = 0.0;
    cand[k++] = 0.0;
    for (size_t i = 0; i < u->n_sections; i++) {
        const core_section *s = &u->sections[i];
        for (size_t j = 1; j <= s->elements; j++)
            cand[k++] = j == s->elements ? start + s->length
                                         : start + s->length * (double)j / (double)s->elements;
        start += s->length;
    }
    m->length = start;
    for (size_t i = 0; i < u->n_bodies; i++)
        cand[k++] = u->bodies[i].z;
    for (size_t i = 0; i < u->n_bearings; i++)
        cand[k++] = u->bearings[i].z;
    if (u->has_generator)
        cand[k++] = u->generator.hub_z;
    if (u->has_turbine)
        cand[k++] = u->turbine.z;
    qsort(cand, n_cand, sizeof *cand, cmp_double);
    /* Merge near-coincident positions; the shaft end L wins over a component just past it. */
    size_t n = 1;
    for (size_t i = 1; i < n_cand; i++) {
        if (cand[i] - cand[n - 1] > MERGE_TOL)
            cand[n++] = cand[i];
    }
    if (cand[n - 1] < m->length)
        cand[n - 1] = m->length; /* only moves by < MERGE_TOL */
    if (n > CORE_MAX_NODES) {
        rc = core_err_set(err, CORE_E_LIMIT, "core_model_create",
                          "The mesh needs %zu nodes, more than %d.", n, CORE_MAX_NODES);
        goto out;
    }
    m->n_nodes = n;
    m->z = core_malloc(n * sizeof *m->z);
    m->ke = core_malloc((n - 1) * CORE_FE_ELEM_SIZE * sizeof *m->ke);
    m->me = core_malloc((n - 1) * CORE_FE_ELEM_SIZE * sizeof *m->me);
    m->ge = core_malloc((n - 1) * CORE_FE_ELEM_SIZE * sizeof *m->ge);
    m->body_node = core_malloc(u->n_bodies * sizeof *m->body_node);
    m->bearing_node = core_malloc(u->n_bearings * sizeof *m->bearing_node);
    m->support_dof = core_malloc(u->n_bearings * sizeof *m->support_dof);
    if (!m->z || !m->ke || !m->me || !m->ge || !m->body_node || !m->bearing_node ||
        !m->support_dof) {
        rc = core_err_set(err, CORE_E_NOMEM, "core_model_create", "Out of memory.");
        goto out;
    }
    memcpy(m->z, cand, n * sizeof *m->z);
    /* Each element takes the section containing its midpoint. */
    size_t sec = 0;
    double sec_end = u->sections[0].length;
    for (size_t e = 0; e + 1 < n; e++) {
        double mid = 0.5 * (m->z[e] + m->z[e + 1]);
        while (mid > sec_end && sec + 1 < u->n_sections) {
            sec++;
            sec_end += u->sections[sec].length;
        }
        core_fe_shaft_element(&u->sections[sec], m->z[e + 1] - m->z[e], u->theory,
                              core_fe_shaft_opts(u), m->ke + e * CORE_FE_ELEM_SIZE,
                              m->me + e * CORE_FE_ELEM_SIZE, m->ge + e * CORE_FE_ELEM_SIZE);
    }
    for (size_t i = 0; i < u->n_bodies; i++)
        m->body_node[i] = nearest_node(m->z, n, u->bodies[i].z);
    for (size_t i = 0; i < u->n_bearings; i++)
        m->bearing_node[i] = nearest_node(m->z, n, u->bearings[i].z);
    /* support DOFs after every shaft node's block, in bearing order */
    m->n_supports = 0;
    for (size_t i = 0; i < u->n_bearings; i++)
        m->support_dof[i] =
            u->bearings[i].has_support ? n * CORE_DOF_PER_NODE + 2 * m->n_supports++ : (size_t)-1;
    m->gen_node = u->has_generator ? nearest_node(m->z, n, u->generator.hub_z) : (size_t)-1;
    m->turb_node = u->has_turbine ? nearest_node(m->z, n, u->turbine.z) : (size_t)-1;
    rc = band_order(m, err);
out:
    core_free(cand);
    return rc;
}

core_code core_model_create(const core_unit *unit, core_model **out, core_err *err)
{
    if (!out)
        return core_err_set(err, CORE_E_INVALID, __func__, "No output pointer.");
    *out = NULL;
    if (!unit)
        return core_err_set(err, CORE_E_INVALID, __func__, "No unit.");
    double length = 0.0;
    core_code rc = validate(unit, &length, err);
    if (rc)
        return rc;
    core_model *m = core_calloc(1, sizeof *m);
    if (!m)
        return core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    rc = copy_unit(m, unit, err);
    if (rc)
        goto fail;
    rc = build_mesh(m, err);
    if (rc)
        goto fail;
    const core_generator *g = &m->unit.generator;
    if (m->unit.has_generator && g->model == CORE_UMP_LINEAR)
        core_ump_linear_km(g->k_radial, g->k_tangential, g->rim_height, g->rim_offset, m->km);
    *out = m;
    return CORE_OK;
fail:
    core_model_destroy(m);
    return rc;
}

core_code core_model_create_km(
    const core_unit *unit, core_model_km_fn km_fn, void *km_ctx, core_model **out, core_err *err)
{
    if (out)
        *out = NULL;
    if (!km_fn || !unit || !unit->has_generator)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "A magnetic-stiffness function needs a unit with a generator.");
    core_code rc = core_model_create(unit, out, err);
    if (rc == CORE_OK) {
        (*out)->km_fn = km_fn;
        (*out)->km_ctx = km_ctx;
    }
    return rc;
}

void core_model_destroy(core_model *model)
{
    if (!model)
        return;
    core_free(model->band_pos);
    core_free(model->support_dof);
    core_free(model->bearing_node);
    core_free(model->body_node);
    core_free(model->ge);
    core_free(model->me);
    core_free(model->ke);
    core_free(model->z);
    core_free(model->tables);
    core_free(model->bearings);
    core_free(model->bodies);
    core_free(model->sections);
    core_free(model);
}

size_t core_model_n_nodes(const core_model *model)
{
    return model->n_nodes;
}

size_t core_model_n_dof(const core_model *model)
{
    return model->n_nodes * CORE_DOF_PER_NODE + 2 * model->n_supports;
}

size_t core_model_n_shaft_dof(const core_model *model)
{
    return model->n_nodes * CORE_DOF_PER_NODE;
}

size_t core_model_n_supports(const core_model *model)
{
    return model->n_supports;
}

size_t core_model_support_dof(const core_model *model, size_t bearing)
{
    return bearing < model->unit.n_bearings ? model->support_dof[bearing] : (size_t)-1;
}

double core_model_node_z(const core_model *model, size_t node)
{
    return node < model->n_nodes ? model->z[node] : NAN;
}

double core_model_length(const core_model *model)
{
    return model->length;
}

size_t core_model_body_node(const core_model *model, size_t body)
{
    return body < model->unit.n_bodies ? model->body_node[body] : (size_t)-1;
}

size_t core_model_bearing_node(const core_model *model, size_t bearing)
{
    return bearing < model->unit.n_bearings ? model->bearing_node[bearing] : (size_t)-1;
}

size_t core_model_generator_node(const core_model *model)
{
    return model->gen_node;
}

size_t core_model_turbine_node(const core_model *model)
{
    return model->turb_node;
}

const core_unit *core_model_unit(const core_model *model)
{
    return &model->unit;
}

static void
coef_lerp(const core_bearing_coef *a, const core_bearing_coef *b, double t, core_bearing_coef *out)
{
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            out->k[i][j] = a->k[i][j] + t * (b->k[i][j] - a->k[i][j]);
            out->c[i][j] = a->c[i][j] + t * (b->c[i][j] - a->c[i][j]);
            out->m[i][j] = a->m[i][j] + t * (b->m[i][j] - a->m[i][j]);
        }
    }
}

void core_model_bearing_coef(const core_model *model,
                             size_t bearing,
                             double omega,
                             core_bearing_coef *out)
{
    const core_bearing *b = &model->bearings[bearing];
    size_t n = b->n_table;
    if (n == 0) {
        *out = b->coef;
    } else if (!(omega > b->table[0].omega)) {
        *out = b->table[0]; /* clamped below (and for NaN: the caller checks omega) */
    } else if (omega >= b->table[n - 1].omega) {
        *out = b->table[n - 1];
    } else {
        size_t lo = 0, hi = n - 1; /* table[lo].omega < omega < table[hi].omega */
        while (hi - lo > 1) {
            size_t mid = lo + (hi - lo) / 2;
            if (b->table[mid].omega <= omega)
                lo = mid;
            else
                hi = mid;
        }
        double t = (omega - b->table[lo].omega) / (b->table[hi].omega - b->table[lo].omega);
        coef_lerp(&b->table[lo], &b->table[hi], t, out);
    }
    out->omega = omega;
}

core_code core_model_set_bearing_coef(core_model *model,
                                      size_t bearing,
                                      const core_bearing_coef *coef,
                                      core_err *err)
{
    if (!model || !coef || bearing >= model->unit.n_bearings)
        return core_err_set(err, CORE_E_INVALID, __func__, "No model, coefficients or bearing.");
    core_bearing *b = &model->bearings[bearing];
    if (b->n_table)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "Bearing %zu has a speed table, not constant coefficients.", bearing);
    if (!coef_finite(coef))
        return core_err_set(err, CORE_E_NONFINITE, __func__,
                            "A coefficient of bearing %zu is not finite.", bearing);
    b->coef = *coef;
    return CORE_OK;
}

/* Where assembly writes: a dense n x n column-major matrix (pos == NULL), or LAPACK general
 * band storage of the band-ordered matrix, kl = ku = kd, ld = 2 kd + 1 (pos = band rows). */
typedef struct sink {
    double *a; /* NULL: this matrix is skipped */
    size_t n;
    const size_t *pos;
    size_t kd;
} sink;

static size_t sink_size(const sink *s)
{
    return s->pos ? (2 * s->kd + 1) * s->n : s->n * s->n;
}

static void put(const sink *s, size_t i, size_t j, double v)
{
    if (!s->pos) {
        s->a[i + j * s->n] += v;
        return;
    }
    size_t pi = s->pos[i], pj = s->pos[j];
    s->a[s->kd + pi - pj + pj * (2 * s->kd + 1)] += v;
}

/* dst += s * el(8 x 8) of element e (nodes e, e+1). */
static void add_element(const sink *dst, size_t e, const double *el, double s)
{
    size_t base = e * CORE_DOF_PER_NODE;
    for (size_t j = 0; j < CORE_FE_ELEM_DOF; j++)
        for (size_t i = 0; i < CORE_FE_ELEM_DOF; i++)
            put(dst, base + i, base + j, s * el[i + CORE_FE_ELEM_DOF * j]);
}

/* dst(rows ri, ri+1; cols ci, ci+1) += s * a[2][2] (a[row][col]). */
static void add_2x2(const sink *dst, size_t ri, size_t ci, const double a[2][2], double s)
{
    for (size_t i = 0; i < 2; i++)
        for (size_t j = 0; j < 2; j++)
            put(dst, ri + i, ci + j, s * a[i][j]);
}

/* Bearing b's 2x2 coefficient a (times s) between its journal (x, y of its node) and its
 * support, or ground when it has none: the force on the journal is -a (u_j - u_s), on the
 * support +a (u_j - u_s). */
static void
add_bearing(const sink *dst, const core_model *m, size_t b, const double a[2][2], double s)
{
    size_t dj = core_dof(m->bearing_node[b], CORE_DOF_X), ds = m->support_dof[b];
    add_2x2(dst, dj, dj, a, s);
    if (ds == (size_t)-1)
        return;
    add_2x2(dst, dj, ds, a, -s);
    add_2x2(dst, ds, dj, a, -s);
    add_2x2(dst, ds, ds, a, s);
}

static void add_rigid_mass(const sink *dst, const core_model *m, double s)
{
    for (size_t b = 0; b < m->unit.n_bodies; b++) {
        const core_rigid_body *rb = &m->bodies[b];
        size_t node = m->body_node[b];
        const double diag[4] = {rb->mass, rb->mass, rb->jt, rb->jt};
        for (int d = 0; d < 4; d++) {
            size_t i = core_dof(node, d);
            put(dst, i, i, s * diag[d]);
        }
    }
}

/* The one assembly of core_model_assemble and core_model_assemble_band (fe.h). */
static core_code assemble(const core_model *model, double omega, const sink out[4], core_err *err)
{
    if (!isfinite(omega))
        return core_err_set(err, CORE_E_NONFINITE, "core_model_assemble",
                            "The spin is not finite.");
    size_t n_el = model->n_nodes - 1;
    double a = model->unit.damping_mass, b = model->unit.damping_stiffness;
    const sink *M = out[0].a ? &out[0] : NULL, *C = out[1].a ? &out[1] : NULL;
    const sink *G = out[2].a ? &out[2] : NULL, *K = out[3].a ? &out[3] : NULL;
    for (int i = 0; i < 4; i++)
        if (out[i].a)
            memset(out[i].a, 0, sink_size(&out[i]) * sizeof(double));
    for (size_t e = 0; e < n_el; e++) {
        const double *ke = model->ke + e * CORE_FE_ELEM_SIZE;
        const double *me = model->me + e * CORE_FE_ELEM_SIZE;
        if (M)
            add_element(M, e, me, 1.0);
        if (K)
            add_element(K, e, ke, 1.0);
        if (G)
            add_element(G, e, model->ge + e * CORE_FE_ELEM_SIZE, 1.0);
        if (C) {
            if (a != 0.0)
                add_element(C, e, me, a);
            if (b != 0.0)
                add_element(C, e, ke, b);
        }
    }
    if (M)
        add_rigid_mass(M, model, 1.0);
    if (C && a != 0.0)
        add_rigid_mass(C, model, a);
    if (G) {
        for (size_t i = 0; i < model->unit.n_bodies; i++) {
            size_t rx = core_dof(model->body_node[i], CORE_DOF_RX);
            size_t ry = core_dof(model->body_node[i], CORE_DOF_RY);
            put(G, rx, ry, model->bodies[i].jp);
            put(G, ry, rx, -model->bodies[i].jp);
        }
    }
    for (size_t i = 0; i < model->unit.n_bearings; i++) {
        core_bearing_coef c;
        core_model_bearing_coef(model, i, omega, &c);
        if (M)
            add_bearing(M, model, i, c.m, 1.0);
        if (K)
            add_bearing(K, model, i, c.k, 1.0);
        if (C) {
            add_bearing(C, model, i, c.c, 1.0);
            if (a != 0.0)
                add_bearing(C, model, i, c.m, a);
            if (b != 0.0)
                add_bearing(C, model, i, c.k, b);
        }
        size_t ds = model->support_dof[i];
        if (ds == (size_t)-1)
            continue;
        /* the support: point mass on its own DOFs, spring and damper to ground; it is part
         * of the structure, so a M + b K_struct includes it like the bearings */
        const core_bearing *br = &model->bearings[i];
        const double ms[2][2] = {{br->support_m, 0.0}, {0.0, br->support_m}};
        if (M)
            add_2x2(M, ds, ds, ms, 1.0);
        if (K)
            add_2x2(K, ds, ds, br->support_k, 1.0);
        if (C) {
            add_2x2(C, ds, ds, br->support_c, 1.0);
            if (a != 0.0)
                add_2x2(C, ds, ds, ms, a);
            if (b != 0.0)
                add_2x2(C, ds, ds, br->support_k, b);
        }
    }
    /* The magnetic pull is a negative stiffness, never part of K_struct in C. */
    const double *km = NULL;
    double km_buf[16];
    if (K && model->km_fn) {
        core_code rc = model->km_fn(model->km_ctx, omega, km_buf, err);
        if (rc != CORE_OK)
            return rc;
        km = km_buf;
    } else if (K && model->unit.has_generator && model->unit.generator.model == CORE_UMP_LINEAR) {
        km = model->km;
    }
    if (km) {
        size_t d = core_dof(model->gen_node, CORE_DOF_X);
        for (size_t j = 0; j < 4; j++)
            for (size_t i = 0; i < 4; i++)
                put(K, d + i, d + j, -km[i + 4 * j]);
    }
    const char *const names[4] = {"M", "C", "G", "K"};
    for (int i = 0; i < 4; i++)
        if (out[i].a && !finite_all(out[i].a, sink_size(&out[i])))
            return core_err_set(err, CORE_E_NONFINITE, names[i],
                                "The assembled matrix %s has a non-finite entry.", names[i]);
    return CORE_OK;
}

core_code core_model_assemble(const core_model *model,
                              double omega,
                              double *M,
                              double *C,
                              double *G,
                              double *K,
                              core_err *err)
{
    size_t n = core_model_n_dof(model);
    const sink out[4] = {{M, n, NULL, 0}, {C, n, NULL, 0}, {G, n, NULL, 0}, {K, n, NULL, 0}};
    return assemble(model, omega, out, err);
}

size_t core_model_band_kd(const core_model *model)
{
    return model->band_kd;
}

void core_model_band_order(const core_model *model, size_t *pos)
{
    memcpy(pos, model->band_pos, core_model_n_dof(model) * sizeof *pos);
}

void core_band_dynamic(size_t n,
                       size_t kd,
                       const double *M,
                       const double *C,
                       const double *G,
                       double g,
                       const double *K,
                       double w,
                       double _Complex *ab)
{
    size_t ld = 2 * kd + 1, ldab = 3 * kd + 1;
    for (size_t j = 0; j < n; j++) {
        double _Complex *col = ab + j * ldab;
        for (size_t r = 0; r < kd; r++)
            col[r] = 0;
        for (size_t r = 0; r < ld; r++) {
            size_t k = r + j * ld;
            col[kd + r] = (K[k] - w * w * M[k]) + I * (w * (G ? C[k] + g * G[k] : C[k]));
        }
    }
}

core_code core_model_assemble_band(const core_model *model,
                                   double omega,
                                   double *M,
                                   double *C,
                                   double *G,
                                   double *K,
                                   core_err *err)
{
    size_t n = core_model_n_dof(model), kd = model->band_kd;
    const size_t *p = model->band_pos;
    const sink out[4] = {{M, n, p, kd}, {C, n, p, kd}, {G, n, p, kd}, {K, n, p, kd}};
    return assemble(model, omega, out, err);
}

void core_model_ump_linear(const core_model *model, double km[16])
{
    memcpy(km, model->km, sizeof model->km);
}

void core_model_unbalance_force(const core_model *model, double omega, double complex *F)
{
    size_t n = core_model_n_dof(model);
    for (size_t i = 0; i < n; i++)
        F[i] = 0.0;
    for (size_t i = 0; i < model->unit.n_bodies; i++) {
        const core_rigid_body *rb = &model->bodies[i];
        double amp = rb->mass * rb->unb_eccentricity * omega * omega;
        double complex f = amp * (cos(rb->unb_phase) + I * sin(rb->unb_phase));
        size_t node = model->body_node[i];
        F[core_dof(node, CORE_DOF_X)] += f;
        F[core_dof(node, CORE_DOF_Y)] += -I * f;
    }
}

size_t core_model_massless_dofs(const core_model *model, unsigned char *mask)
{
    size_t n = core_model_n_dof(model), n_el = model->n_nodes - 1;
    for (size_t i = 0; i < n; i++)
        mask[i] = 1;
    for (size_t e = 0; e < n_el; e++) {
        const double *me = model->me + e * CORE_FE_ELEM_SIZE;
        size_t base = e * CORE_DOF_PER_NODE;
        for (size_t j = 0; j < CORE_FE_ELEM_DOF; j++)
            for (size_t i = 0; i < CORE_FE_ELEM_DOF; i++)
                if (me[i + CORE_FE_ELEM_DOF * j] != 0.0)
                    mask[base + i] = mask[base + j] = 0;
    }
    for (size_t b = 0; b < model->unit.n_bodies; b++) {
        size_t node = model->body_node[b];
        if (model->bodies[b].mass != 0.0)
            mask[core_dof(node, CORE_DOF_X)] = mask[core_dof(node, CORE_DOF_Y)] = 0;
        if (model->bodies[b].jt != 0.0)
            mask[core_dof(node, CORE_DOF_RX)] = mask[core_dof(node, CORE_DOF_RY)] = 0;
    }
    /* Linear interpolation between rows is zero everywhere only if it is zero at every row. */
    for (size_t b = 0; b < model->unit.n_bearings; b++) {
        const core_bearing *br = &model->bearings[b];
        size_t rows = br->n_table ? br->n_table : 1;
        size_t d = core_dof(model->bearing_node[b], CORE_DOF_X), ds = model->support_dof[b];
        for (size_t r = 0; r < rows; r++) {
            const core_bearing_coef *c = br->n_table ? &br->table[r] : &br->coef;
            for (size_t i = 0; i < 2; i++)
                for (size_t j = 0; j < 2; j++)
                    if (c->m[i][j] != 0.0) {
                        mask[d + i] = mask[d + j] = 0;
                        if (ds != (size_t)-1) /* M_b acts on u_j - u_s */
                            mask[ds + i] = mask[ds + j] = 0;
                    }
        }
        if (ds != (size_t)-1 && br->support_m != 0.0)
            mask[ds] = mask[ds + 1] = 0;
    }
    size_t count = 0;
    for (size_t i = 0; i < n; i++)
        count += mask[i];
    return count;
}
