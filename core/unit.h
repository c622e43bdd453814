/* core/unit.h — the physical description of one hydropower unit, in SI (STYLE U1).
 *
 * Plain data, filled by api/ from JSON (api_unit_parse) or by tests by hand. core only
 * reads it: core_model_create copies what it needs, so the description may be freed after.
 * Arrays are owned by whoever filled the struct (api: api_unit_destroy).
 * Angles in rad, speeds in rad/s; z is measured from the top end of the shaft, downwards
 * (docs/MODEL.md §1). 2×2 matrices are m[row][col] with index 0 = x, 1 = y. */
#ifndef CORE_UNIT_H
#define CORE_UNIT_H

#include <stddef.h>

#define CORE_NAME_MAX 64 /* component names incl. the terminating NUL */

typedef enum core_theory { CORE_THEORY_TIMOSHENKO = 0, CORE_THEORY_EULER_BERNOULLI } core_theory;

/* Shaft element mass: consistent (Nelson's shape functions, the default) or lumped (half the
 * element's mass on each node; with rotary inertia also half its rho I L and rho Ip L). */
typedef enum core_shaft_mass { CORE_MASS_CONSISTENT = 0, CORE_MASS_LUMPED } core_shaft_mass;

/* One shaft section: a uniform hollow cylinder split into `elements` equal elements. */
typedef struct core_section {
    double length;         /* m, > 0 */
    double outer_diameter; /* m, > 0 */
    double inner_diameter; /* m, 0 <= id < od */
    double E;              /* Pa, > 0 */
    double G;              /* Pa, > 0 (api derives it from nu when only nu is given) */
    double rho;            /* kg/m^3, >= 0 (0 = massless shaft, MODEL §2) */
    size_t elements;       /* >= 1 */
} core_section;

typedef struct core_rigid_body {
    char name[CORE_NAME_MAX];
    double z;                /* m */
    double mass;             /* kg, >= 0 */
    double jp;               /* polar moment of inertia, kg m^2, >= 0 */
    double jt;               /* transverse moment of inertia about the node, kg m^2, >= 0 */
    double unb_eccentricity; /* m, mass eccentricity e (unbalance m e), >= 0 */
    double unb_phase;        /* rad, phase phi of the unbalance force (MODEL §4) */
} core_rigid_body;

/* Linear bearing coefficients at one speed: force on the shaft = -k u - c u' - m u''. */
typedef struct core_bearing_coef {
    double omega;   /* rad/s (speed_table rows; unused for constant bearings) */
    double k[2][2]; /* N/m */
    double c[2][2]; /* N s/m */
    double m[2][2]; /* kg */
} core_bearing_coef;

/* A fluid-film bearing's geometry and load (core/bearing_geom.h). */
typedef struct core_bearing_geom core_bearing_geom;

typedef struct core_bearing {
    char name[CORE_NAME_MAX];
    double z;                       /* m */
    core_bearing_coef coef;         /* used when n_table == 0 */
    size_t n_table;                 /* speed_table rows, sorted by omega ascending */
    const core_bearing_coef *table; /* linear interpolation in omega, clamped at the ends */
    /* Coefficients computed from a geometry (NULL: typed k/c or speed_table). Borrowed; the
     * FE model does not read it: api evaluates the geometry at the job's speeds
     * (core_bearing_eval) and passes the rows as `table`. */
    const core_bearing_geom *geometry;
    /* Bearing support (bracket) between the bearing and ground (issue 6; api/bearing_support.c):
     * when has_support, the bearing's K, C, M act on the relative displacement u_journal -
     * u_support, and the support is a point mass support_m on two extra DOFs (x, y) carried
     * to ground by support_k and support_c (m[row][col] as the bearing coefficients). */
    int has_support;
    double support_k[2][2]; /* N/m, direct coefficients > 0 */
    double support_c[2][2]; /* N s/m */
    double support_m;       /* kg, >= 0 (0: massless support) */
} core_bearing;

typedef enum core_ump_model {
    CORE_UMP_NONE = 0,
    CORE_UMP_LINEAR,
    CORE_UMP_NONLINEAR
} core_ump_model;

typedef enum core_ump_law { CORE_UMP_RADIAL = 0, CORE_UMP_COMPONENTWISE } core_ump_law;

/* Generator rim and magnetic pull (MODEL §5). */
typedef struct core_generator {
    double hub_z;      /* m, node where the spider hub attaches */
    double rim_height; /* h, m, >= 0 (0 = point pull at xi = l) */
    double rim_offset; /* l, m, rim centre below hub positive */
    double air_gap;    /* Delta R, m, > 0 */
    core_ump_model model;
    core_ump_law law;
    double k_radial;     /* kR = ke, N/m (api computes it from machine data when given) */
    double k_tangential; /* kT, N/m */
    double stator_ecc_x; /* m */
    double stator_ecc_y; /* m */
} core_generator;

/* Turbine runner and discharge ring (MODEL §6). */
typedef struct core_turbine {
    double z;                 /* m */
    double radius;            /* R, m */
    double clearance;         /* delta, m */
    double contact_stiffness; /* kC, N/m */
    double friction;          /* mu */
    double lateral_fx;        /* N, constant hydraulic force on the turbine node */
    double lateral_fy;        /* N */
    int blades;               /* 0 = not given */
} core_turbine;

typedef struct core_unit {
    char name[128];
    double rated_speed; /* rad/s, 0 = not given */
    core_theory theory;
    int no_rotary_inertia;      /* 1: shaft elements without rho I rotary inertia and without
                                   gyroscopics (T's simplest FE model); 0: with both */
    core_shaft_mass shaft_mass; /* CORE_MASS_CONSISTENT or CORE_MASS_LUMPED */
    size_t n_sections;
    const core_section *sections; /* top to bottom; the shaft spans [0, sum of lengths] */
    size_t n_bodies;
    const core_rigid_body *bodies;
    size_t n_bearings;
    const core_bearing *bearings;
    int has_generator;
    core_generator generator;
    int has_turbine;
    core_turbine turbine;
    double damping_mass;      /* a in C += a M + b K (1/s) */
    double damping_stiffness; /* b (s) */
} core_unit;

#endif
