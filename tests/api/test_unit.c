/* tests/api/test_unit.c — api_unit_parse (docs/API.md "Unit definition"), the JSON helpers
 * (api/json_check.h) and the unit conversions (api/units.h).
 * Expected SI values are computed here from the fixture's numbers with the contract's and
 * docs/MODEL.md's formulas (rpm * 2 pi / 60, G = E / (2 (1 + nu)), MODEL §5 ke), never taken
 * from the parser's output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/problem.h"
#include "api/unit.h"
#include "api/units.h"
#include "core/mem.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* Read tests/data/units/<name> (the test's own I/O; api does none). Caller frees. */
static char *read_fixture(const char *name, size_t *len)
{
    char path[512];
    snprintf(path, sizeof path, "%s/tests/data/units/%s", t_srcdir(), name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = malloc(1 << 16);
    size_t n = buf ? fread(buf, 1, (1 << 16) - 1, f) : 0;
    fclose(f);
    if (buf)
        buf[n] = '\0';
    *len = n;
    return buf;
}

/* Index of the error at pointer ptr whose message contains substr (NULL: any), or -1. */
static int find_err(const api_report *rep, const char *ptr, const char *substr)
{
    for (size_t i = 0; i < rep->n; i++)
        if (strcmp(rep->errors[i].where, ptr) == 0 &&
            (!substr || strstr(rep->errors[i].detail, substr)))
            return (int)i;
    return -1;
}

/* Parse text; expect refusal (API_E_SCHEMA, *out NULL) with an error at ptr containing
 * substr. Returns the number of errors. */
static size_t expect_err(const char *text, const char *ptr, const char *substr, int line)
{
    api_report rep;
    api_unit *u = (api_unit *)&rep; /* must be reset to NULL */
    core_code rc = api_unit_parse(text, strlen(text), &u, &rep);
    if (rc != API_E_SCHEMA || u != NULL || find_err(&rep, ptr, substr) < 0) {
        char what[900];
        snprintf(what, sizeof what, "line %d: want %s '%s'; got rc %d, %zu errors, first %s '%s'",
                 line, ptr, substr ? substr : "", (int)rc, rep.n, rep.n ? rep.errors[0].where : "",
                 rep.n ? rep.errors[0].detail : "");
        t_fail(__FILE__, line, "expect_err", "%s", what);
    } else {
        t_pass();
    }
    api_unit_destroy(u == (api_unit *)&rep ? NULL : u);
    return rep.n;
}
#define EXPECT_ERR(text, ptr, substr) expect_err(text, ptr, substr, __LINE__)

/* Parse text, expecting success; returns the unit (caller destroys) or NULL. */
static api_unit *expect_ok(const char *text, int line)
{
    api_report rep;
    api_unit *u = NULL;
    core_code rc = api_unit_parse(text, strlen(text), &u, &rep);
    if (rc != CORE_OK || !u)
        t_fail(__FILE__, line, "expect_ok", "rc %d, first error %s '%s'", (int)rc,
               rep.n ? rep.errors[0].where : "", rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    return u;
}
#define EXPECT_OK(text) expect_ok(text, __LINE__)

/* A small valid unit to build invalid variants from: shaft length 4.25 m. */
#define MAT          "\"materials\":{\"steel\":{\"E\":2.1e11,\"nu\":0.29,\"rho\":7810}}"
#define SEC          "{\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"steel\",\"elements\":3}"
#define SHAFT        "\"shaft\":{\"sections\":[" SEC "]}"
#define KMAT         "[[1.5e8,5e5],[-5e5,1.45e8]]"
#define BRG          "{\"name\":\"upper guide\",\"z\":0.35,\"k\":" KMAT "}"
#define BASE         MAT "," SHAFT
#define GEN          "\"hub_z\":1.2,\"rim_height\":2.65,\"air_gap\":0.0195"
#define SECDOC(body) "{" MAT ",\"shaft\":{\"sections\":[{" body "}]}}"
#define MATDOC(body) "{\"materials\":{\"steel\":{" body "}}," SHAFT "}"
#define TURB         "\"z\":4.25,\"radius\":1.475,\"clearance\":0.00115,\"contact_stiffness\":1e11"

T_TEST(apiunit_example_si)
{
    /* docs/API.md's example verbatim. Its turbine sits at z = 9.0 on a 2.0 m shaft: the contract's
     * own example is refused, with the sentence docs/API.md shows for this rule. */
    size_t len = 0;
    char *text = read_fixture("example.json", &len);
    T_CHECK(text != NULL);
    if (!text)
        return;
    api_report rep;
    api_unit *u = NULL;
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), API_E_SCHEMA);
    T_CHECK(u == NULL);
    T_CHECK_EQ(rep.n, 1);
    T_CHECK(find_err(&rep, "/turbine/z", "must be within [0, 2]") == 0);
    char *doc = api_problem_json(422, rep.code, NULL, NULL, &rep);
    T_CHECK(doc && strstr(doc, "\"detail\":\"the turbine lies outside the shaft (z = 9 m, "
                               "shaft length 2 m)\""));
    T_CHECK(doc && strstr(doc, "\"message\":\"must be within [0, 2]\""));
    api_free(doc);

    /* With the turbine moved onto the shaft the example is valid. */
    char *t9 = strstr(text, "\"z\": 9.0");
    T_CHECK(t9 != NULL);
    if (t9)
        memcpy(t9, "\"z\": 1.9", 8);
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), CORE_OK);
    const core_unit *cu = api_unit_core(u);
    T_CHECK(cu != NULL);
    if (cu) {
        T_CHECK_STR(api_unit_name(u), "Example 45 MW Kaplan unit");
        T_CHECK_REL(cu->rated_speed, 150 * 2 * PI / 60, 1e-15);
        T_CHECK_EQ(cu->n_sections, 1);
        T_CHECK_REL(cu->sections[0].G, 2.0e11 / (2 * 1.3), 1e-15);
        T_CHECK_EQ(cu->n_bearings, 1);
        T_CHECK_REL(cu->bearings[0].coef.k[1][0], -5.0e5, 0);
        T_CHECK_REL(cu->bearings[0].coef.c[0][1], 5.0e3, 0);
        T_CHECK(cu->has_generator && cu->generator.model == CORE_UMP_LINEAR);
        T_CHECK_REL(cu->generator.k_radial, 3.31e8, 0);
        T_CHECK_REL(cu->turbine.z, 1.9, 0);
    }
    api_unit_destroy(u);
    free(text);
}

T_TEST(apiunit_full_si)
{
    size_t len = 0;
    char *text = read_fixture("full.json", &len);
    T_CHECK(text != NULL);
    if (!text)
        return;
    api_report rep;
    api_unit *u = NULL;
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), CORE_OK);
    T_CHECK_EQ(rep.n, 0);
    const core_unit *cu = api_unit_core(u);
    if (!cu) {
        free(text);
        return;
    }
    T_CHECK_STR(cu->name, "Test unit 2.385 (high-entropy values)");
    T_CHECK_REL(cu->rated_speed, 187.5 * 2 * PI / 60, 1e-15);
    T_CHECK_EQ(cu->theory, CORE_THEORY_EULER_BERNOULLI);
    T_CHECK_EQ(cu->n_sections, 2);
    T_CHECK_REL(cu->sections[0].length, 2.385, 0);
    T_CHECK_REL(cu->sections[0].inner_diameter, 0.125, 0);
    T_CHECK_REL(cu->sections[0].E, 2.07e11, 0);
    T_CHECK_REL(cu->sections[0].G, 2.07e11 / (2 * (1 + 0.287)), 1e-15); /* G from nu */
    T_CHECK_REL(cu->sections[0].rho, 7830, 0);
    T_CHECK_EQ(cu->sections[0].elements, 3);
    T_CHECK_REL(cu->sections[1].G, 2.64e10, 0); /* G wins over nu (docs/API.md) */
    T_CHECK_REL(cu->sections[1].rho, 0, 0);
    T_CHECK_REL(cu->sections[1].inner_diameter, 0, 0);
    T_CHECK_EQ(cu->sections[1].elements, 7);

    T_CHECK_EQ(cu->n_bodies, 2);
    T_CHECK_STR(cu->bodies[0].name, "generator rotor");
    T_CHECK_REL(cu->bodies[0].z, 1.72, 0);
    T_CHECK_REL(cu->bodies[0].mass, 175500, 0);
    T_CHECK_REL(cu->bodies[0].jp, 1523000, 0);
    T_CHECK_REL(cu->bodies[0].jt, 700000, 0);
    T_CHECK_REL(cu->bodies[0].unb_eccentricity, 0.00031, 0);
    T_CHECK_REL(cu->bodies[0].unb_phase, PI / 2, 1e-15); /* phase_deg 90 */
    T_CHECK_REL(cu->bodies[1].unb_eccentricity, 0, 0);

    T_CHECK_EQ(cu->n_bearings, 2);
    const core_bearing *b0 = &cu->bearings[0], *b1 = &cu->bearings[1];
    T_CHECK_EQ(b0->n_table, 0);
    /* [[xx, xy], [yx, yy]] -> k[row][col] */
    T_CHECK_REL(b0->coef.k[0][0], 1.5e8, 0);
    T_CHECK_REL(b0->coef.k[0][1], 5.0e5, 0);
    T_CHECK_REL(b0->coef.k[1][0], -5.0e5, 0);
    T_CHECK_REL(b0->coef.k[1][1], 1.45e8, 0);
    T_CHECK_REL(b0->coef.c[1][1], 2.9e6, 0);
    T_CHECK_REL(b0->coef.m[0][1], 0.25, 0);
    T_CHECK_REL(b0->coef.m[1][0], -0.5, 0);
    T_CHECK_STR(b1->name, "turbine guide");
    T_CHECK_EQ(b1->n_table, 3);
    if (b1->n_table == 3) {
        T_CHECK_REL(b1->table[0].omega, 0, 0);
        T_CHECK_REL(b1->table[1].omega, 150 * 2 * PI / 60, 1e-15);
        T_CHECK_REL(b1->table[2].omega, 300 * 2 * PI / 60, 1e-15);
        T_CHECK_REL(b1->table[0].k[1][1], 2.2e8, 0);
        T_CHECK_REL(b1->table[0].c[0][0], 0, 0); /* c, m default to zero */
        T_CHECK_REL(b1->table[1].k[1][0], -1.0e7, 0);
        T_CHECK_REL(b1->table[2].c[0][1], 1.0e4, 0);
        T_CHECK_REL(b1->table[2].m[1][1], 8.5, 0);
    }

    T_CHECK(cu->has_generator);
    const core_generator *g = &cu->generator;
    T_CHECK_EQ(g->model, CORE_UMP_NONLINEAR);
    T_CHECK_EQ(g->law, CORE_UMP_COMPONENTWISE);
    T_CHECK_REL(g->rim_height, 2.65, 0);
    T_CHECK_REL(g->rim_offset, 0.35, 0);
    T_CHECK_REL(g->air_gap, 0.0195, 0);
    /* ke = mu0 pi Ss^2 Rs^3 h / (2 p^2 dR^3), mu0 = 4e-7 pi (MODEL §5, T 10) */
    double mu0 = 4e-7 * PI;
    double ke = mu0 * PI * pow(61500, 2) * pow(3.215, 3) * 2.65 / (2 * pow(20, 2) * pow(0.0195, 3));
    T_CHECK_REL(g->k_radial, ke, 1e-13);
    T_CHECK_REL(g->k_tangential, 1.25e7, 0);
    T_CHECK_REL(g->stator_ecc_x, 0.0021, 0);
    T_CHECK_REL(g->stator_ecc_y, -0.0013, 0);

    T_CHECK(cu->has_turbine);
    T_CHECK_REL(cu->turbine.z, 9.0, 0);
    T_CHECK_REL(cu->turbine.radius, 1.475, 0);
    T_CHECK_REL(cu->turbine.clearance, 0.00115, 0);
    T_CHECK_REL(cu->turbine.contact_stiffness, 1e11, 0);
    T_CHECK_REL(cu->turbine.friction, 0.185, 0);
    T_CHECK_REL(cu->turbine.lateral_fx, 55000, 0);
    T_CHECK_REL(cu->turbine.lateral_fy, -12500, 0);
    T_CHECK_EQ(cu->turbine.blades, 6);
    T_CHECK_REL(cu->damping_mass, 0.0125, 0);
    T_CHECK_REL(cu->damping_stiffness, 2.5e-4, 0);
    api_unit_destroy(u);

    /* The body need not be NUL-terminated: parse only a prefix that is the whole document. */
    text[len] = 'x';
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), CORE_OK);
    api_unit_destroy(u);
    free(text);
}

T_TEST(apiunit_defaults)
{
    api_unit *u = EXPECT_OK("{" BASE "}");
    const core_unit *cu = api_unit_core(u);
    if (cu) {
        T_CHECK_STR(cu->name, "");
        T_CHECK_REL(cu->rated_speed, 0, 0);
        T_CHECK_EQ(cu->theory, CORE_THEORY_TIMOSHENKO);
        T_CHECK_EQ(cu->n_bodies, 0);
        T_CHECK_EQ(cu->n_bearings, 0);
        T_CHECK(!cu->has_generator && !cu->has_turbine);
    }
    api_unit_destroy(u);
    /* elements default 1; generator without magnetic_pull: model none; rim height 0 */
    u = EXPECT_OK("{" MAT ",\"shaft\":{\"sections\":[{\"length\":4.25,\"outer_diameter\":0.62,"
                  "\"material\":\"steel\"}]},\"generator\":{\"hub_z\":1.2,\"air_gap\":0.0195},"
                  "\"turbine\":{" TURB "}}");
    cu = api_unit_core(u);
    if (cu) {
        T_CHECK_EQ(cu->sections[0].elements, 1);
        T_CHECK_EQ(cu->generator.model, CORE_UMP_NONE);
        T_CHECK_EQ(cu->generator.law, CORE_UMP_RADIAL);
        T_CHECK_REL(cu->generator.rim_height, 0, 0);
        T_CHECK_REL(cu->turbine.friction, 0, 0);
        T_CHECK_EQ(cu->turbine.blades, 0);
    }
    api_unit_destroy(u);
    /* typed k may stand beside a geometry (issue 6), which is still checked */
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":" KMAT
               ",\"geometry\":{\"type\":\"plain\"}}]}",
               "/bearings/0/geometry/diameter", "is required");
    api_unit_destroy(NULL);
    T_CHECK(api_unit_core(NULL) == NULL);
}

T_TEST(apiunit_syntax)
{
    api_report rep;
    api_unit *u = NULL;
    /* '}' at byte 9 is where a value was expected */
    const char *bad = "{\"name\": }";
    T_CHECK_EQ(api_unit_parse(bad, strlen(bad), &u, &rep), API_E_SYNTAX);
    T_CHECK(u == NULL);
    T_CHECK_EQ(rep.n, 1);
    T_CHECK_STR(rep.errors[0].where, "");
    T_CHECK(strstr(rep.errors[0].detail, "byte offset 9") != NULL);
    T_CHECK_EQ(api_http_status(rep.code), 400);
    /* data after the document: byte 13 is the 'x' */
    const char *trail = "{"
                        "\"name\":\"a\"} x";
    T_CHECK_EQ(api_unit_parse(trail, strlen(trail), &u, &rep), API_E_SYNTAX);
    T_CHECK(strstr(rep.errors[0].detail, "byte offset 13") != NULL);
    T_CHECK_EQ(api_unit_parse("", 0, &u, &rep), API_E_SYNTAX);
    T_CHECK_EQ(api_unit_parse(NULL, 0, &u, &rep), API_E_SYNTAX);
    /* len cuts a valid document short */
    const char *ok = "{" BASE "}";
    T_CHECK_EQ(api_unit_parse(ok, strlen(ok) - 1, &u, &rep), API_E_SYNTAX);
    T_CHECK(u == NULL);
    /* well-formed but not an object */
    T_CHECK_EQ(api_unit_parse("[1]", 3, &u, &rep), API_E_SCHEMA);
    T_CHECK_STR(rep.errors[0].where, "");
    /* rep may be NULL; out may not */
    T_CHECK_EQ(api_unit_parse(bad, strlen(bad), &u, NULL), API_E_SYNTAX);
    T_CHECK_EQ(api_unit_parse(ok, strlen(ok), NULL, &rep), CORE_E_INVALID);
}

T_TEST(apiunit_required_types)
{
    EXPECT_ERR("{" MAT "}", "/shaft", "is required");
    EXPECT_ERR("{" SHAFT "}", "/materials", "is required");
    EXPECT_ERR("{" BASE ",\"rated_speed_rpm\":\"150\"}", "/rated_speed_rpm", "must be a number");
    EXPECT_ERR("{" BASE ",\"rated_speed_rpm\":null}", "/rated_speed_rpm", "must be a number");
    EXPECT_ERR("{" BASE ",\"rated_speed_rpm\":1e999}", "/rated_speed_rpm", "finite");
    EXPECT_ERR("{" BASE ",\"rated_speed_rpm\":-150}", "/rated_speed_rpm", "must be > 0");
    EXPECT_ERR("{" BASE ",\"name\":7}", "/name", "must be a string");
    EXPECT_ERR("{" MAT ",\"shaft\":[]}", "/shaft", "must be an object");
    EXPECT_ERR("{" BASE ",\"bearings\":{}}", "/bearings", "must be an array");
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[7]}", "/rigid_bodies/0", "must be an object");
    EXPECT_ERR("{" BASE ",\"generator\":[]}", "/generator", "must be an object");
    EXPECT_ERR("{" MAT ",\"shaft\":{}}", "/shaft/sections", "is required");
    EXPECT_ERR("{" MAT ",\"shaft\":{\"sections\":[]}}", "/shaft/sections", "at least one");
    EXPECT_ERR("{" MAT ",\"shaft\":{\"theory\":\"rayleigh\",\"sections\":[" SEC "]}}",
               "/shaft/theory", "'timoshenko' or 'euler-bernoulli'");
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1}]}", "/rigid_bodies/0/mass", "is required");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"k\":" KMAT "}]}", "/bearings/0/z", "is required");
    EXPECT_ERR("{" BASE ",\"generator\":{\"hub_z\":1}}", "/generator/air_gap", "is required");
    EXPECT_ERR("{" BASE ",\"turbine\":{\"z\":1,\"radius\":1.4,\"clearance\":0.001}}",
               "/turbine/contact_stiffness", "is required");
    /* read-only echo members are accepted and ignored, whatever their type */
    api_unit_destroy(EXPECT_OK("{" BASE ",\"id\":\"u-17\",\"revision\":3,\"created_at\":null,"
                               "\"updated_at\":\"2026-01-02T00:00:00Z\"}"));
}

T_TEST(apiunit_nonphysical)
{
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1,\"mass\":-175.5}]}", "/rigid_bodies/0/mass",
               "must be >= 0");
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1,\"mass\":175.5,\"Jp\":-1.5}]}",
               "/rigid_bodies/0/Jp", ">= 0");
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1,\"mass\":175.5,\"Jt\":-1.5}]}",
               "/rigid_bodies/0/Jt", ">= 0");
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1,\"mass\":175.5,\"unbalance\":"
               "{\"eccentricity\":-0.0003}}]}",
               "/rigid_bodies/0/unbalance/eccentricity", ">= 0");
    EXPECT_ERR(SECDOC("\"length\":-4.25,\"outer_diameter\":0.62,\"material\":\"steel\""),
               "/shaft/sections/0/length", "must be > 0");
    EXPECT_ERR(SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"inner_diameter\":0.62,"
                      "\"material\":\"steel\""),
               "/shaft/sections/0/inner_diameter", "less than outer_diameter");
    EXPECT_ERR(SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"inner_diameter\":0.71,"
                      "\"material\":\"steel\""),
               "/shaft/sections/0/inner_diameter", "less than outer_diameter");
    EXPECT_ERR(SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"inner_diameter\":-0.1,"
                      "\"material\":\"steel\""),
               "/shaft/sections/0/inner_diameter", ">= 0");
    EXPECT_ERR(SECDOC("\"length\":4.25,\"outer_diameter\":0,\"material\":\"steel\""),
               "/shaft/sections/0/outer_diameter", "> 0");
    EXPECT_ERR(
        SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"steel\",\"elements\":0"),
        "/shaft/sections/0/elements", "[1, 2000]");
    EXPECT_ERR(
        SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"steel\",\"elements\":2001"),
        "/shaft/sections/0/elements", "[1, 2000]");
    EXPECT_ERR(
        SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"steel\",\"elements\":2.5"),
        "/shaft/sections/0/elements", "must be an integer");
    EXPECT_ERR(SECDOC("\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"iron\""),
               "/shaft/sections/0/material", "unknown material 'iron'");

    EXPECT_ERR(MATDOC("\"E\":0,\"nu\":0.29,\"rho\":7810"), "/materials/steel/E", "must be > 0");
    EXPECT_ERR(MATDOC("\"E\":2.1e11,\"nu\":0.29,\"rho\":-7810"), "/materials/steel/rho", ">= 0");
    EXPECT_ERR(MATDOC("\"E\":2.1e11,\"nu\":0.5,\"rho\":7810"), "/materials/steel/nu", "(-1, 0.5)");
    EXPECT_ERR(MATDOC("\"E\":2.1e11,\"nu\":-1,\"rho\":7810"), "/materials/steel/nu", "(-1, 0.5)");
    EXPECT_ERR(MATDOC("\"E\":2.1e11,\"rho\":7810"), "/materials/steel", "needs nu or G");
    EXPECT_ERR(MATDOC("\"E\":2.1e11,\"G\":-8e10,\"rho\":7810"), "/materials/steel/G", "> 0");
    EXPECT_ERR("{\"materials\":{\"steel\":7}," SHAFT "}", "/materials/steel", "must be an object");

    EXPECT_ERR("{" BASE ",\"generator\":{\"hub_z\":1.2,\"air_gap\":0}}", "/generator/air_gap",
               "must be > 0");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"rim_height\":-1}}", "/generator/rim_height",
               NULL);
    /* |e| = hypot(0.012, 0.016) = 0.02 >= 0.0195 */
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN
               ",\"stator_eccentricity\":{\"x\":0.012,\"y\":0.016}}}",
               "/generator/stator_eccentricity", "smaller than the air gap");
    EXPECT_ERR("{" BASE ",\"turbine\":{\"z\":4.25,\"radius\":1.475,\"clearance\":0,"
               "\"contact_stiffness\":1e11}}",
               "/turbine/clearance", "must be > 0");
    EXPECT_ERR("{" BASE ",\"turbine\":{" TURB ",\"friction\":-0.185}}", "/turbine/friction",
               ">= 0");
    EXPECT_ERR("{" BASE ",\"turbine\":{" TURB ",\"radius\":0}}", "/turbine/radius", NULL);
    EXPECT_ERR("{" BASE ",\"turbine\":{" TURB ",\"blades\":0}}", "/turbine/blades", "integer");
    EXPECT_ERR("{" BASE ",\"damping\":{\"stiffness_proportional\":-2.5e-4}}",
               "/damping/stiffness_proportional", ">= 0");
    EXPECT_ERR("{" BASE ",\"damping\":{\"mass_proportional\":-0.0125}}",
               "/damping/mass_proportional", ">= 0");
}

T_TEST(apiunit_positions)
{
    /* shaft length 4.25 m: [0, 4.25]; ends included */
    api_unit_destroy(EXPECT_OK("{" BASE ",\"bearings\":[{\"z\":0,\"k\":" KMAT
                               "},{\"z\":4.25,\"k\":" KMAT "}]}"));
    api_report rep;
    api_unit *u = NULL;
    const char *doc =
        "{" BASE ",\"bearings\":[{\"name\":\"upper guide\",\"z\":12.0,\"k\":" KMAT "}]}";
    T_CHECK_EQ(api_unit_parse(doc, strlen(doc), &u, &rep), API_E_SCHEMA);
    T_CHECK(find_err(&rep, "/bearings/0/z", "must be within [0, 4.25]") >= 0);
    char *pj = api_problem_json(422, rep.code, NULL, NULL, &rep);
    T_CHECK(pj && strstr(pj, "\"detail\":\"bearing 'upper guide' lies outside the shaft "
                             "(z = 12 m, shaft length 4.25 m)\""));
    T_CHECK(pj && strstr(pj, "{\"pointer\":\"/bearings/0/z\",\"message\":\"must be within "
                             "[0, 4.25]\"}"));
    api_free(pj);
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":-0.001,\"mass\":1}]}", "/rigid_bodies/0/z",
               "must be within [0, 4.25]");
    EXPECT_ERR("{" BASE ",\"generator\":{\"hub_z\":4.3,\"air_gap\":0.0195}}", "/generator/hub_z",
               "must be within");
    EXPECT_ERR("{" BASE ",\"turbine\":{\"z\":5,\"radius\":1.475,\"clearance\":0.00115,"
               "\"contact_stiffness\":1e11}}",
               "/turbine/z", "must be within");
    /* sum of section lengths: 2.385 + 1.865 = 4.25 */
    EXPECT_ERR("{" MAT ",\"shaft\":{\"sections\":[{\"length\":2.385,\"outer_diameter\":0.6,"
               "\"material\":\"steel\"},{\"length\":1.865,\"outer_diameter\":0.5,"
               "\"material\":\"steel\"}]},\"bearings\":[{\"z\":4.26,\"k\":" KMAT "}]}",
               "/bearings/0/z", "[0, 4.25]");
    /* 0.7 + 0.1 = 0.7999999999999999 in binary: a bearing at the bottom end z = 0.8 is on the
     * shaft and is clamped onto its end */
    api_unit *u2 = EXPECT_OK("{" MAT ",\"shaft\":{\"sections\":[{\"length\":0.7,"
                             "\"outer_diameter\":0.6,\"material\":\"steel\"},{\"length\":0.1,"
                             "\"outer_diameter\":0.5,\"material\":\"steel\"}]},\"bearings\":"
                             "[{\"z\":0.8,\"k\":" KMAT "}]}");
    if (u2)
        T_CHECK(api_unit_core(u2)->bearings[0].z == 0.7 + 0.1);
    api_unit_destroy(u2);
    /* an invalid section length: positions are not checked against a wrong L */
    size_t n = EXPECT_ERR("{" MAT ",\"shaft\":{\"sections\":[{\"length\":-1,\"outer_diameter\":0.6,"
                          "\"material\":\"steel\"}]},\"bearings\":[{\"z\":2,\"k\":" KMAT "}]}",
                          "/shaft/sections/0/length", NULL);
    T_CHECK_EQ(n, 1);
}

T_TEST(apiunit_bearings)
{
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":[[1.5e8,0]]}]}", "/bearings/0/k",
               "2x2 matrix");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":[[1.5e8,0],[0]]}]}", "/bearings/0/k/1",
               "2x2 matrix");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":[[1.5e8,0],[0,1,2]]}]}", "/bearings/0/k/1",
               "2x2 matrix");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":1.5e8}]}", "/bearings/0/k", "2x2 matrix");
    EXPECT_ERR("{" BASE ",\"bearings\":[" BRG ",{\"z\":1,\"k\":[[\"1.5e8\",0],[0,1]]}]}",
               "/bearings/1/k/0/0", "must be a number");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":[[1.5e8,0],[0,-1.5e8]]}]}",
               "/bearings/0/k/1/1", "direct coefficient");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":" KMAT ",\"c\":[[-3e6,0],[0,3e6]]}]}",
               "/bearings/0/c/0/0", "direct coefficient");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":" KMAT ",\"m\":[[1,2]]}]}", "/bearings/0/m",
               "2x2");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1}]}", "/bearings/0/k", "is required");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"geometry\":{\"type\":\"plain\"}}]}",
               "/bearings/0/geometry/diameter", "is required");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":" KMAT ",\"speed_table\":[{\"speed_rpm\":0,"
               "\"k\":" KMAT "}]}]}",
               "/bearings/0/speed_table", "not both");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"c\":" KMAT ",\"speed_table\":[{\"speed_rpm\":0,"
               "\"k\":" KMAT "}]}]}",
               "/bearings/0/c", "not allowed with speed_table");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[]}]}", "/bearings/0/speed_table",
               "at least one row");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[{\"speed_rpm\":0}]}]}",
               "/bearings/0/speed_table/0/k", "is required");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[{\"k\":" KMAT "}]}]}",
               "/bearings/0/speed_table/0/speed_rpm", "is required");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[{\"speed_rpm\":-5,\"k\":" KMAT
               "}]}]}",
               "/bearings/0/speed_table/0/speed_rpm", ">= 0");
    /* rows strictly ascending: 150 after 300, and 300 after 300 */
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[{\"speed_rpm\":300,\"k\":" KMAT
               "},{\"speed_rpm\":150,\"k\":" KMAT "}]}]}",
               "/bearings/0/speed_table/1/speed_rpm", "strictly ascending");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[{\"speed_rpm\":0,\"k\":" KMAT
               "},{\"speed_rpm\":300,\"k\":" KMAT "},{\"speed_rpm\":300,\"k\":" KMAT "}]}]}",
               "/bearings/0/speed_table/2/speed_rpm", "strictly ascending");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"speed_table\":[{\"speed_rpm\":0,\"k\":" KMAT
               ",\"c\":[[1,2],[3]]}]}]}",
               "/bearings/0/speed_table/0/c/1", "2x2");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":" KMAT ",\"min_speed_rpm\":-1}]}",
               "/bearings/0/min_speed_rpm", ">= 0");
}

T_TEST(apiunit_generator_pull)
{
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"quadratic\","
               "\"k_radial\":3.31e8}}}",
               "/generator/magnetic_pull/model", "'none', 'linear' or 'nonlinear'");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"k_radial\":3.31e8}}}",
               "/generator/magnetic_pull/model", "is required");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"linear\"}}}",
               "/generator/magnetic_pull/k_radial", "is required");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"linear\","
               "\"k_radial\":-3.31e8}}}",
               "/generator/magnetic_pull/k_radial", ">= 0");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"linear\","
               "\"k_radial\":3.31e8,\"law\":\"axial\"}}}",
               "/generator/magnetic_pull/law", "'radial' or 'componentwise'");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"linear\","
               "\"k_radial\":3.31e8,\"stator_bore_radius\":3.215,\"linear_current_density\":"
               "61500,\"pole_pairs\":20}}}",
               "/generator/magnetic_pull", "not both");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"linear\","
               "\"stator_bore_radius\":3.215,\"linear_current_density\":61500}}}",
               "/generator/magnetic_pull/pole_pairs", "is required with machine data");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"linear\","
               "\"stator_bore_radius\":3.215,\"linear_current_density\":61500,"
               "\"pole_pairs\":2.5}}}",
               "/generator/magnetic_pull/pole_pairs", "integer");
    /* a point pull (h = 0) with machine data: ke = ... h ... would be 0 */
    EXPECT_ERR("{" BASE ",\"generator\":{\"hub_z\":1.2,\"rim_height\":0,\"air_gap\":0.0195,"
               "\"magnetic_pull\":{\"model\":\"linear\",\"stator_bore_radius\":3.215,"
               "\"linear_current_density\":61500,\"pole_pairs\":20}}}",
               "/generator/rim_height", "machine data");
    /* linear pull from machine data: the same formula as for nonlinear */
    api_unit *u = EXPECT_OK("{" BASE ",\"generator\":{\"hub_z\":1.2,\"rim_height\":1.85,"
                            "\"air_gap\":0.0235,\"magnetic_pull\":{\"model\":\"linear\","
                            "\"stator_bore_radius\":2.41,\"linear_current_density\":48250,"
                            "\"pole_pairs\":14}}}");
    const core_unit *cu = api_unit_core(u);
    if (cu) {
        double ke = 4e-7 * PI * PI * 48250.0 * 48250.0 * 2.41 * 2.41 * 2.41 * 1.85 /
                    (2.0 * 14 * 14 * 0.0235 * 0.0235 * 0.0235);
        T_CHECK_REL(cu->generator.k_radial, ke, 1e-13);
        T_CHECK_EQ(cu->generator.model, CORE_UMP_LINEAR);
    }
    api_unit_destroy(u);
}

T_TEST(apiunit_unknown_members_names)
{
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1,\"mas\":175.5}]}", "/rigid_bodies/0/mas",
               "unknown member 'mas'");
    EXPECT_ERR("{" BASE ",\"bearings\":[{\"z\":1,\"k\":" KMAT ",\"stiffnes\":1}]}",
               "/bearings/0/stiffnes", "unknown member 'stiffnes'");
    EXPECT_ERR("{" BASE ",\"rated_speed\":150}", "/rated_speed", "unknown member");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"magnetic_pull\":{\"model\":\"none\","
               "\"kradial\":1}}}",
               "/generator/magnetic_pull/kradial", "unknown member");
    EXPECT_ERR("{" BASE ",\"turbine\":{" TURB ",\"lateral_force\":{\"x\":1,\"z\":2}}}",
               "/turbine/lateral_force/z", "unknown member");
    EXPECT_ERR("{" BASE ",\"generator\":{" GEN ",\"stator_eccentricity\":{\"xx\":0}}}",
               "/generator/stator_eccentricity/xx", "unknown member");
    EXPECT_ERR("{" BASE ",\"damping\":{\"gamma\":0.01}}", "/damping/gamma", "unknown member");
    EXPECT_ERR("{" MAT ",\"shaft\":{\"sections\":[" SEC "],\"kind\":1}}", "/shaft/kind",
               "unknown member");
    EXPECT_ERR("{" MAT ",\"shaft\":{\"sections\":[{\"length\":4.25,\"outer_diameter\":0.62,"
               "\"material\":\"steel\",\"id\":0.1}]}}",
               "/shaft/sections/0/id", "unknown member");
    EXPECT_ERR(
        "{\"materials\":{\"steel\":{\"E\":2.1e11,\"nu\":0.29,\"rho\":7810,\"Nu\":0.3}}," SHAFT "}",
        "/materials/steel/Nu", "unknown member");
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"z\":1,\"mass\":1,\"unbalance\":{\"eccentricity\":0,"
               "\"phase\":1}}]}",
               "/rigid_bodies/0/unbalance/phase", "unknown member");
    /* a member given twice */
    EXPECT_ERR("{" BASE ",\"name\":\"a\",\"name\":\"b\"}", "/name", "duplicate member");
    EXPECT_ERR("{\"materials\":{\"steel\":{\"E\":2.1e11,\"nu\":0.29,\"rho\":7810},\"steel\":"
               "{\"E\":2e11,\"nu\":0.3,\"rho\":7800}}," SHAFT "}",
               "/materials/steel", "duplicate member");
    /* an unknown member's pointer is escaped (RFC 6901) */
    EXPECT_ERR("{" BASE ",\"a/b~c\":1}", "/a~1b~0c", "unknown member 'a/b~c'");
    /* an escaped material name in the pointer */
    EXPECT_ERR(
        "{\"materials\":{\"st/eel\":{\"E\":-1,\"nu\":0.29,\"rho\":7810}},\"shaft\":"
        "{\"sections\":[{\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"st/eel\"}]}}",
        "/materials/st~1eel/E", "> 0");

    /* duplicate component names, across bodies and bearings */
    EXPECT_ERR("{" BASE ",\"rigid_bodies\":[{\"name\":\"upper guide\",\"z\":1,\"mass\":1}],"
               "\"bearings\":[" BRG "]}",
               "/bearings/0/name", "duplicate component name 'upper guide' (also /rigid_bodies/0)");
    EXPECT_ERR("{" BASE ",\"bearings\":[" BRG "," BRG "]}", "/bearings/1/name",
               "duplicate component name");
    /* names: at most CORE_NAME_MAX - 1 = 63 bytes; 64 is refused */
    char doc[1024];
    char name[80];
    memset(name, 'n', 63);
    name[63] = '\0';
    snprintf(doc, sizeof doc, "{" BASE ",\"bearings\":[{\"name\":\"%s\",\"z\":1,\"k\":" KMAT "}]}",
             name);
    api_unit *u = EXPECT_OK(doc);
    T_CHECK(u && strlen(api_unit_core(u)->bearings[0].name) == 63);
    api_unit_destroy(u);
    memset(name, 'n', 64);
    name[64] = '\0';
    snprintf(doc, sizeof doc, "{" BASE ",\"bearings\":[{\"name\":\"%s\",\"z\":1,\"k\":" KMAT "}]}",
             name);
    EXPECT_ERR(doc, "/bearings/0/name", "at most 63 bytes");
    snprintf(doc, sizeof doc, "{" BASE ",\"rigid_bodies\":[{\"name\":\"%s\",\"z\":1,\"mass\":1}]}",
             name);
    EXPECT_ERR(doc, "/rigid_bodies/0/name", "at most 63 bytes");
    snprintf(
        doc, sizeof doc,
        "{\"materials\":{\"%s\":{\"E\":2e11,\"nu\":0.3,\"rho\":7800}},"
        "\"shaft\":{\"sections\":[{\"length\":1,\"outer_diameter\":0.5,\"material\":\"%s\"}]}}",
        name, name);
    char mptr[API_PTR_MAX];
    snprintf(mptr, sizeof mptr, "/materials/%s", name);
    EXPECT_ERR(doc, mptr, "at most 63 bytes");
    char big[200];
    memset(big, 'u', 128);
    big[128] = '\0';
    snprintf(doc, sizeof doc, "{" BASE ",\"name\":\"%s\"}", big);
    EXPECT_ERR(doc, "/name", "at most 127 bytes");
    EXPECT_ERR("{" BASE ",\"name\":\"\xff\xfe\"}", "/name", "UTF-8");
}

T_TEST(apiunit_limits)
{
    /* API_MAX_SECTIONS + 1 sections */
    char *doc = malloc((API_MAX_SECTIONS + 1) * 80 + 256);
    T_CHECK(doc != NULL);
    if (!doc)
        return;
    size_t o = (size_t)sprintf(doc, "{" MAT ",\"shaft\":{\"sections\":[");
    for (int i = 0; i < API_MAX_SECTIONS + 1; i++)
        o += (size_t)sprintf(doc + o, "%s" SEC, i ? "," : "");
    sprintf(doc + o, "]}}");
    char at_most[32];
    snprintf(at_most, sizeof at_most, "at most %d entries", API_MAX_SECTIONS);
    EXPECT_ERR(doc, "/shaft/sections", at_most);
    /* a body beyond API_MAX_BODY_BYTES is refused before parsing: 413 */
    size_t big_len = (size_t)API_MAX_BODY_BYTES + 1;
    char *big = malloc(big_len);
    T_CHECK(big != NULL);
    if (big) {
        memset(big, ' ', big_len);
        big[0] = '{';
        big[big_len - 1] = '}';
        api_report rep;
        api_unit *u = NULL;
        T_CHECK_EQ(api_unit_parse(big, big_len, &u, &rep), API_E_TOO_LARGE);
        T_CHECK(u == NULL);
        T_CHECK_EQ(api_http_status(rep.code), 413);
        /* one byte less is parsed (and refused for its content, not its size) */
        T_CHECK_EQ(api_unit_parse(big, big_len - 1, &u, &rep), API_E_SYNTAX);
        free(big);
    }
    /* 2 x 1100 elements > API_MAX_ELEMENTS */
    const char *many = "{" MAT ",\"shaft\":{\"sections\":[{\"length\":1,\"outer_diameter\":0.5,"
                       "\"material\":\"steel\",\"elements\":1100},{\"length\":1,"
                       "\"outer_diameter\":0.5,\"material\":\"steel\",\"elements\":1100}]}}";
    EXPECT_ERR(many, "/shaft/sections", "too many elements");
    T_CHECK(2200 > API_MAX_ELEMENTS);
    /* 33 bearings > API_MAX_BEARINGS */
    o = (size_t)sprintf(doc, "{" BASE ",\"bearings\":[");
    for (int i = 0; i < 33; i++)
        o += (size_t)sprintf(doc + o, "%s{\"z\":1,\"k\":1}", i ? "," : "");
    sprintf(doc + o, "]}");
    EXPECT_ERR(doc, "/bearings", "at most 32 entries");
    free(doc);
}

T_TEST(apiunit_several_errors)
{
    size_t len = 0;
    char *text = read_fixture("invalid_multi.json", &len);
    T_CHECK(text != NULL);
    if (!text)
        return;
    api_report rep;
    api_unit *u = NULL;
    T_CHECK_EQ(api_unit_parse(text, len, &u, &rep), API_E_SCHEMA);
    T_CHECK(u == NULL);
    T_CHECK_EQ(rep.n, 3);
    T_CHECK_EQ(rep.n_dropped, 0);
    T_CHECK(find_err(&rep, "/shaft/sections/0/inner_diameter", "less than") >= 0);
    T_CHECK(find_err(&rep, "/bearings/0/z", "must be within [0, 9]") >= 0);
    T_CHECK(find_err(&rep, "/bearings/1/stiffnes", "unknown member 'stiffnes'") >= 0);
    free(text);

    /* 40 unknown members: API_MAX_ERRORS kept, the rest counted */
    char doc[2048];
    size_t o = (size_t)snprintf(doc, sizeof doc, "{" BASE);
    for (int i = 0; i < 40; i++)
        o += (size_t)snprintf(doc + o, sizeof doc - o, ",\"x%d\":%d", i, i);
    snprintf(doc + o, sizeof doc - o, "}");
    T_CHECK_EQ(api_unit_parse(doc, strlen(doc), &u, &rep), API_E_SCHEMA);
    T_CHECK_EQ(rep.n, API_MAX_ERRORS);
    T_CHECK_EQ(rep.n_dropped, 40 - API_MAX_ERRORS);
    T_CHECK_STR(rep.errors[0].where, "/x0");
    T_CHECK_STR(rep.errors[31].where, "/x31");
}

T_TEST(apiunit_oom)
{
    /* Fail each core allocation in turn (STYLE X4): CORE_E_NOMEM and nothing leaked (ASan),
     * until the parse needs no more allocations than armed and succeeds. cJSON's own
     * allocations use malloc and are not injected. */
    size_t len = 0;
    char *text = read_fixture("full.json", &len);
    T_CHECK(text != NULL);
    if (!text)
        return;
    int done = 0;
    long n;
    for (n = 1; n < 100 && !done; n++) {
        api_report rep;
        api_unit *u = NULL;
        core_fault_arm(n);
        core_code rc = api_unit_parse(text, len, &u, &rep);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(u == NULL);
            T_CHECK_EQ(rep.code, CORE_E_NOMEM);
            T_CHECK_EQ(rep.n, 1);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            T_CHECK(u != NULL);
            done = 1;
        }
        api_unit_destroy(u);
    }
    T_CHECK(done);
    T_CHECK(n > 5); /* pctx, unit, sections, bodies, bearings, one speed table */
    free(text);
}

T_TEST(apiunit_pointer_escape)
{
    char buf[32];
    T_CHECK_EQ(api_json_pointer_escape(buf, sizeof buf, "a/b"), 4);
    T_CHECK_STR(buf, "a~1b");
    T_CHECK_EQ(api_json_pointer_escape(buf, sizeof buf, "m~n/"), 6);
    T_CHECK_STR(buf, "m~0n~1");
    T_CHECK_EQ(api_json_pointer_escape(buf, sizeof buf, ""), 0);
    T_CHECK_STR(buf, "");
    /* truncation never splits an escape: "ab~" would be an invalid pointer */
    T_CHECK_EQ(api_json_pointer_escape(buf, 4, "ab/c"), 5);
    T_CHECK_STR(buf, "ab");
    T_CHECK_EQ(api_json_pointer_escape(buf, 4, "abcdef"), 6);
    T_CHECK_STR(buf, "abc");
    char p[API_PTR_MAX];
    api_ptr_key(p, "/materials", "light/alloy");
    T_CHECK_STR(p, "/materials/light~1alloy");
    api_ptr_index(p, "/bearings/1/k", 0);
    T_CHECK_STR(p, "/bearings/1/k/0");
    api_ptr_key(p, "", "");
    T_CHECK_STR(p, "/"); /* RFC 6901: "/" is the member named "" */
    T_CHECK(api_utf8_valid("h\xc3\xa4llo \xe2\x82\xac \xf0\x9f\x98\x80"));
    T_CHECK(!api_utf8_valid("\xc0\xaf"));         /* overlong '/' */
    T_CHECK(!api_utf8_valid("\xed\xa0\x80"));     /* surrogate */
    T_CHECK(!api_utf8_valid("\xf4\x90\x80\x80")); /* > U+10FFFF */
    T_CHECK(!api_utf8_valid("\xe2\x82"));         /* cut short */
}

T_TEST(apiunit_units)
{
    /* 1 rev/min = 2 pi / 60 rad/s; 180 deg = pi rad; 1 Hz = 2 pi rad/s = 60 rpm */
    T_CHECK_REL(api_rpm_to_rad_s(187.5), 187.5 * 2 * PI / 60, 1e-15);
    T_CHECK_REL(api_rad_s_to_rpm(19.634954084936208), 187.5, 1e-15);
    T_CHECK_REL(api_deg_to_rad(-37.5), -37.5 * PI / 180, 1e-15);
    T_CHECK_REL(api_rad_to_deg(PI / 2), 90, 1e-15);
    T_CHECK_REL(api_rad_s_to_hz(2 * PI * 2.385), 2.385, 1e-15);
    T_CHECK_REL(api_hz_to_rad_s(2.385), 2 * PI * 2.385, 1e-15);
    T_CHECK_REL(api_hz_to_rpm(2.385), 143.1, 1e-15);
}

/* Free-text "description" and display names on the generator and turbine are accepted
 * (examples/ cite their sources there); they are still type- and size-checked. */
T_TEST(apiunit_description_and_labels)
{
    api_unit *u = EXPECT_OK("{" BASE ",\"description\":\"paper F, Table 1; shaft chosen\","
                            "\"generator\":{\"name\":\"G1\"," GEN "},"
                            "\"turbine\":{\"name\":\"Kaplan runner\"," TURB "}}");
    if (u) {
        T_CHECK(api_unit_core(u)->has_generator);
        T_CHECK(api_unit_core(u)->has_turbine);
    }
    api_unit_destroy(u);
    EXPECT_ERR("{" BASE ",\"description\":42}", "/description", NULL);
    EXPECT_ERR("{" BASE ",\"turbine\":{\"name\":7," TURB "}}", "/turbine/name", NULL);
}
