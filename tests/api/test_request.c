/* tests/api/test_request.c — api_request_parse (docs/API.md "Analysis requests").
 * Expected speeds come from the contract's definitions: steps points, both ends included,
 * rpm * 2 pi / 60 rad/s. */
#include <stdio.h>
#include <string.h>

#include "api/limits.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/mem.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

/* A unit with named components for unbalance-response points (shaft 4.25 m). */
static const char unit_json[] =
    "{\"materials\":{\"steel\":{\"E\":2.1e11,\"nu\":0.29,\"rho\":7810}},"
    "\"shaft\":{\"sections\":[{\"length\":4.25,\"outer_diameter\":0.62,\"material\":\"steel\","
    "\"elements\":4}]},"
    "\"rigid_bodies\":[{\"name\":\"generator rotor\",\"z\":1.2,\"mass\":175500}],"
    "\"bearings\":[{\"name\":\"upper guide\",\"z\":0.35,\"k\":[[1.5e8,0],[0,1.5e8]]}],"
    "\"generator\":{\"hub_z\":1.2,\"air_gap\":0.0195}}";

static api_unit *make_unit(void)
{
    api_unit *u = NULL;
    api_report rep;
    api_unit_parse(unit_json, strlen(unit_json), &u, &rep);
    return u;
}

static int find_err(const api_report *rep, const char *ptr, const char *substr)
{
    for (size_t i = 0; i < rep->n; i++)
        if (strcmp(rep->errors[i].where, ptr) == 0 &&
            (!substr || strstr(rep->errors[i].detail, substr)))
            return (int)i;
    return -1;
}

static void
expect_err(const api_unit *unit, const char *text, const char *ptr, const char *substr, int line)
{
    api_report rep;
    api_request *req = (api_request *)&rep; /* must be reset to NULL */
    core_code rc = api_request_parse(text, strlen(text), unit, &req, &rep);
    if (rc != API_E_SCHEMA || req != NULL || find_err(&rep, ptr, substr) < 0)
        t_fail(__FILE__, line, "expect_err", "want %s '%s'; got rc %d, %zu errors, first %s '%s'",
               ptr, substr ? substr : "", (int)rc, rep.n, rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    if (req != (api_request *)&rep)
        api_request_destroy(req);
}
#define EXPECT_ERR(unit, text, ptr, substr) expect_err(unit, text, ptr, substr, __LINE__)

static api_request *parse_ok(const api_unit *unit, const char *text, int line)
{
    api_report rep;
    api_request *req = NULL;
    core_code rc = api_request_parse(text, strlen(text), unit, &req, &rep);
    if (rc != CORE_OK || !req)
        t_fail(__FILE__, line, "parse_ok", "rc %d, first error %s '%s'", (int)rc,
               rep.n ? rep.errors[0].where : "", rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    return req;
}
#define PARSE_OK(unit, text) parse_ok(unit, text, __LINE__)

T_TEST(apireq_modal)
{
    api_request *r = PARSE_OK(NULL, "{\"type\":\"modal\",\"speed_rpm\":187.5,\"modes\":8}");
    if (r) {
        T_CHECK_EQ(r->type, API_ANALYSIS_MODAL);
        T_CHECK_EQ(r->n_speeds, 1);
        T_CHECK_REL(r->speeds_rpm[0], 187.5, 0);
        T_CHECK_REL(r->omegas[0], 187.5 * 2 * PI / 60, 1e-15);
        T_CHECK_EQ(r->n_modes, 8);
    }
    api_request_destroy(r);
    r = PARSE_OK(NULL, "{\"type\":\"modal\",\"speed_rpm\":0}");
    if (r) {
        T_CHECK_EQ(r->n_modes, 10); /* docs/API.md default */
        T_CHECK_REL(r->omegas[0], 0, 0);
    }
    api_request_destroy(r);
    T_CHECK_STR(api_analysis_name(API_ANALYSIS_MODAL), "modal");
    T_CHECK_STR(api_analysis_name(API_ANALYSIS_CAMPBELL), "campbell");
    T_CHECK_STR(api_analysis_name(API_ANALYSIS_UNBALANCE_RESPONSE), "unbalance_response");
    api_request_destroy(NULL);
}

T_TEST(apireq_campbell)
{
    /* docs/API.md's example: 101 points from 0 to 500 rpm, both ends included: 5 rpm apart */
    api_request *r = PARSE_OK(NULL, "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":500,"
                                    "\"steps\":101},\"modes\":8,\"orders\":[1,2,5]}");
    if (r) {
        T_CHECK_EQ(r->type, API_ANALYSIS_CAMPBELL);
        T_CHECK_EQ(r->n_speeds, 101);
        T_CHECK_REL(r->speeds_rpm[0], 0, 0);
        T_CHECK_REL(r->speeds_rpm[37], 185, 1e-15);
        T_CHECK_REL(r->speeds_rpm[100], 500, 0);
        T_CHECK_REL(r->omegas[100], 500 * 2 * PI / 60, 1e-15);
        T_CHECK_EQ(r->n_modes, 8);
        T_CHECK_EQ(r->n_orders, 3);
        T_CHECK_REL(r->orders[2], 5, 0);
    }
    api_request_destroy(r);
    /* 7 points from 37.5 to 412.5 rpm: step 62.5; default orders [1] */
    r = PARSE_OK(NULL,
                 "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":37.5,\"to\":412.5,\"steps\":7}}");
    if (r) {
        T_CHECK_EQ(r->n_speeds, 7);
        T_CHECK_REL(r->speeds_rpm[3], 225, 1e-15);
        T_CHECK_REL(r->omegas[1], 100 * 2 * PI / 60, 1e-15);
        T_CHECK_EQ(r->n_orders, 1);
        T_CHECK_REL(r->orders[0], 1, 0);
        T_CHECK_EQ(r->n_modes, 10);
    }
    api_request_destroy(r);
    /* non-integer orders are allowed (e.g. vortex rope 0.3) */
    r = PARSE_OK(NULL, "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":300,\"steps\":2},"
                       "\"orders\":[0.3,1,6]}");
    if (r)
        T_CHECK_REL(r->orders[0], 0.3, 0);
    api_request_destroy(r);
}

T_TEST(apireq_unbalance)
{
    api_unit *u = make_unit();
    T_CHECK(u != NULL);
    api_request *r = PARSE_OK(u, "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":10,"
                                 "\"to\":250,\"steps\":25},\"nodes\":[\"generator rotor\","
                                 "\"upper guide\",\"generator\",3]}");
    if (r) {
        T_CHECK_EQ(r->type, API_ANALYSIS_UNBALANCE_RESPONSE);
        T_CHECK_EQ(r->n_speeds, 25);
        T_CHECK_REL(r->speeds_rpm[24], 250, 0);
        T_CHECK_REL(r->speeds_rpm[1], 20, 1e-15);
        T_CHECK_EQ(r->n_points, 4);
        T_CHECK_STR(r->points[0].label, "generator rotor");
        T_CHECK_EQ(r->points[0].is_node, 0);
        T_CHECK_STR(r->points[2].label, "generator");
        T_CHECK_EQ(r->points[3].is_node, 1);
        T_CHECK_EQ(r->points[3].node, 3);
        T_CHECK_STR(r->points[3].label, "node 3");
    }
    api_request_destroy(r);
    r = PARSE_OK(u, "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":10,\"to\":250,"
                    "\"steps\":25}}");
    if (r)
        T_CHECK_EQ(r->n_points, 0); /* every rigid body and bearing */
    api_request_destroy(r);
    const char *range = "\"speed_rpm\":{\"from\":10,\"to\":250,\"steps\":25}";
    char doc[512];
    snprintf(doc, sizeof doc,
             "{\"type\":\"unbalance_response\",%s,\"nodes\":[\"upper guide\","
             "\"lower guide\"]}",
             range);
    EXPECT_ERR(u, doc, "/nodes/1", "unknown component 'lower guide'");
    /* the unit has no turbine */
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[\"turbine\"]}",
             range);
    EXPECT_ERR(u, doc, "/nodes/0", "unknown component");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[-1]}", range);
    EXPECT_ERR(u, doc, "/nodes/0", ">= 0");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[0,2.5]}", range);
    EXPECT_ERR(u, doc, "/nodes/1", "node index");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[0,%d]}", range,
             API_MAX_NODES);
    EXPECT_ERR(u, doc, "/nodes/1", "node index");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[true]}", range);
    EXPECT_ERR(u, doc, "/nodes/0", "component name or a node index");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[]}", range);
    EXPECT_ERR(u, doc, "/nodes", "at least one");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":\"upper guide\"}",
             range);
    EXPECT_ERR(u, doc, "/nodes", "must be an array");
    snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"modes\":4}", range);
    EXPECT_ERR(u, doc, "/modes", "unknown member");
    EXPECT_ERR(u, "{\"type\":\"unbalance_response\",\"speed_rpm\":150}", "/speed_rpm",
               "must be a range");
    /* API_MAX_POINTS + 1 points */
    size_t o =
        (size_t)snprintf(doc, sizeof doc, "{\"type\":\"unbalance_response\",%s,\"nodes\":[", range);
    for (int i = 0; i <= API_MAX_POINTS; i++)
        o += (size_t)snprintf(doc + o, sizeof doc - o, "%s%d", i ? "," : "", i % 10);
    snprintf(doc + o, sizeof doc - o, "]}");
    EXPECT_ERR(u, doc, "/nodes", "at most 64 entries");
    api_unit_destroy(u);
}

T_TEST(apireq_rules)
{
    EXPECT_ERR(NULL, "{\"speed_rpm\":150}", "/type", "is required");
    EXPECT_ERR(NULL, "{\"type\":7,\"speed_rpm\":150}", "/type", "must be a string");
    EXPECT_ERR(NULL, "{\"type\":\"sweeps\",\"speed_rpm\":150}", "/type",
               "unknown analysis type 'sweeps'; supported: modal, campbell, "
               "unbalance_response");
    EXPECT_ERR(NULL, "{\"type\":\"modal\"}", "/speed_rpm", "is required");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":{\"from\":0,\"to\":500,\"steps\":11}}",
               "/speed_rpm", "must be a number for a modal analysis");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":-150}", "/speed_rpm", ">= 0");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":1e999}", "/speed_rpm", "finite");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":0}", "/modes", "[1, 100]");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":101}", "/modes", "[1, 100]");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":2.5}", "/modes", "integer");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":150,\"orders\":[1]}", "/orders",
               "unknown member 'orders'");
    EXPECT_ERR(NULL, "{\"type\":\"modal\",\"speed_rpm\":150,\"modez\":8}", "/modez",
               "unknown member 'modez'");
    EXPECT_ERR(NULL, "{\"type\":\"campbell\",\"speed_rpm\":150}", "/speed_rpm", "must be a range");
    const char *c0 = "{\"type\":\"campbell\",\"speed_rpm\":{";
    char doc[512];
    snprintf(doc, sizeof doc, "%s\"from\":0,\"to\":500,\"steps\":1}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/steps", "[2, 1001]");
    snprintf(doc, sizeof doc, "%s\"from\":0,\"to\":500,\"steps\":1002}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/steps", "[2, 1001]");
    snprintf(doc, sizeof doc, "%s\"from\":0,\"to\":500}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/steps", "is required");
    snprintf(doc, sizeof doc, "%s\"from\":300,\"to\":300,\"steps\":5}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/to", "greater than from");
    snprintf(doc, sizeof doc, "%s\"from\":300,\"to\":150,\"steps\":5}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/to", "greater than from");
    snprintf(doc, sizeof doc, "%s\"from\":-10,\"to\":150,\"steps\":5}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/from", ">= 0");
    snprintf(doc, sizeof doc, "%s\"from\":0,\"to\":150,\"steps\":5,\"step\":1}}", c0);
    EXPECT_ERR(NULL, doc, "/speed_rpm/step", "unknown member");
    snprintf(doc, sizeof doc, "%s\"from\":0,\"to\":150,\"steps\":5},\"orders\":[1,-2]}", c0);
    EXPECT_ERR(NULL, doc, "/orders/1", "> 0");
    snprintf(doc, sizeof doc, "%s\"from\":0,\"to\":150,\"steps\":5},\"orders\":[]}", c0);
    EXPECT_ERR(NULL, doc, "/orders", "at least one");
    snprintf(doc, sizeof doc,
             "%s\"from\":0,\"to\":150,\"steps\":5},\"orders\":[1,2,3,4,5,6,7,8,9,10,11,12,13,14,"
             "15,16,17]}",
             c0);
    EXPECT_ERR(NULL, doc, "/orders", "at most 16 entries");

    /* several errors in one request */
    api_report rep;
    api_request *req = NULL;
    const char *multi = "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":150,\"steps\":0},"
                        "\"modes\":0,\"orders\":[\"1\"],\"x\":1}";
    T_CHECK_EQ(api_request_parse(multi, strlen(multi), NULL, &req, &rep), API_E_SCHEMA);
    T_CHECK(req == NULL);
    T_CHECK_EQ(rep.n, 4);
    T_CHECK(find_err(&rep, "/x", "unknown member") >= 0);
    T_CHECK(find_err(&rep, "/orders/0", "must be a number") >= 0);
    T_CHECK(find_err(&rep, "/modes", NULL) >= 0);
    T_CHECK(find_err(&rep, "/speed_rpm/steps", NULL) >= 0);

    /* syntax and shape */
    T_CHECK_EQ(api_request_parse("{\"type\":", 8, NULL, &req, &rep), API_E_SYNTAX);
    T_CHECK_STR(rep.errors[0].where, "");
    T_CHECK(strstr(rep.errors[0].detail, "byte offset") != NULL);
    T_CHECK_EQ(api_request_parse("\"modal\"", 7, NULL, &req, &rep), API_E_SCHEMA);
    T_CHECK(req == NULL);
    T_CHECK_EQ(api_request_parse("{}", 2, NULL, NULL, &rep), CORE_E_INVALID);
}

T_TEST(apireq_oom)
{
    /* each core allocation in turn (request, omegas, speeds_rpm): CORE_E_NOMEM, no leak */
    const char *text = "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":500,\"steps\":101},"
                       "\"orders\":[1,2]}";
    int done = 0;
    long n;
    for (n = 1; n < 20 && !done; n++) {
        api_report rep;
        api_request *req = NULL;
        core_fault_arm(n);
        core_code rc = api_request_parse(text, strlen(text), NULL, &req, &rep);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(req == NULL);
            T_CHECK_EQ(rep.code, CORE_E_NOMEM);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            done = 1;
        }
        api_request_destroy(req);
    }
    T_CHECK(done);
    T_CHECK_EQ(n, 5); /* three allocations fail in turn, the fourth run succeeds */
}
