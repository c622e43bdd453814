/* api/unit_int.h — what the unit parse's files share (api/unit.c: the document, materials and
 * shaft; api/unit_components.c: rigid bodies and bearings; api/unit_generator.c: generator,
 * turbine, damping). Not for other modules (STYLE L4): they see api/unit.h. */
#ifndef API_UNIT_INT_H
#define API_UNIT_INT_H

#include <cjson/cJSON.h>

#include "api/limits.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/bearing_geom.h"
#include "core/unit.h"

struct api_unit {
    core_unit u;
    core_section *sections;
    core_rigid_body *bodies;
    core_bearing *bearings;
    core_bearing_coef *tables[API_MAX_BEARINGS]; /* speed tables, owned (u's are const) */
    core_bearing_geom geoms[API_MAX_BEARINGS];   /* bearing geometries (api/bearing_geom.c) */
    unsigned char typed[API_MAX_BEARINGS];       /* k or speed_table given (api/bearing_int.h) */
    double op_min_rpm, op_max_rpm; /* operating_speed_range_rpm {min, max}; 0 = not given */
    double runaway_rpm;            /* runaway_speed_rpm; 0 = not given */
};

typedef struct api_unit_material {
    const char *name; /* borrowed from the cJSON tree */
    double E, G, rho;
} api_unit_material;

typedef struct api_unit_ctx {
    api_report *rep;
    api_unit *unit;
    int oom;
    int have_length; /* every section length valid: positions can be checked */
    double length;   /* m */
    size_t n_mats;
    api_unit_material mats[API_MAX_MATERIALS];
} api_unit_ctx;

/* ---- helpers (api/unit.c) ----------------------------------------------------------------- */

int api_unit_has_member(const cJSON *obj, const char *key);
void api_unit_copy_name(char *dst, size_t cap, const char *src);
/* "bearing 'upper guide'" or, unnamed, "bearing /bearings/1" — for sentences. */
void api_unit_label(char *dst, size_t cap, const char *kind, const char *name, const char *ptr);
/* A position on the shaft, [0, L], clamped onto an end within 1e-9 L (api/unit.c). */
void api_unit_check_z(
    api_unit_ctx *c, const char *ptr, const char *key, double *z, const char *who);
/* Reject a non-object item (adds "must be an object"); 1 when it is one. */
int api_unit_want_object(api_unit_ctx *c, const cJSON *item, const char *ptr);
/* A 2x2 matrix [[xx, xy], [yx, yy]] -> m[row][col]; diag_nonneg: direct coefficients >= 0.
 * 1 when fully valid. api_unit_get_matrix: the optional member key of obj. */
int api_unit_parse_matrix(
    api_unit_ctx *c, const cJSON *item, const char *ptr, double m[2][2], int diag_nonneg);
void api_unit_get_matrix(api_unit_ctx *c,
                         const cJSON *obj,
                         const char *ptr,
                         const char *key,
                         double m[2][2],
                         int diag_nonneg);

/* ---- the parts (api/unit_components.c, api/unit_generator.c) ------------------------------ */

/* "rigid_bodies" or "bearings" of root: an optional array of objects. */
void api_unit_parse_components(api_unit_ctx *c, const cJSON *root, const char *key);
/* two components of one name are an error (requests and results refer to them by name) */
void api_unit_check_names(api_unit_ctx *c);
void api_unit_parse_generator(api_unit_ctx *c, const cJSON *obj);
void api_unit_parse_turbine(api_unit_ctx *c, const cJSON *obj);
void api_unit_parse_damping(api_unit_ctx *c, const cJSON *obj);

#endif
