/* tests/fuzz/fuzz_unit.c — libFuzzer target for the JSON input side (STYLE X4): every byte
 * string must give CORE_OK or a report, never a crash, a leak or UB; a refused document
 * always yields a valid problem document.
 *
 * Built and run by `make fuzz` (clang's libFuzzer; seeds in tests/fuzz/corpus/fuzz_unit,
 * .ci/run runs it for 60 s). By hand: `make fuzz FUZZ_SECONDS=600`, or build it with
 * `make CC=clang build/fuzz/fuzz_unit` and run it with libFuzzer's own options.
 * The input is tried as a unit and as an analysis request (against the unit when it parsed,
 * else against none). */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "api/job.h"
#include "api/problem.h"
#include "api/request.h"
#include "api/unit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_problem(const api_report *rep)
{
    char *doc = api_problem_json(api_http_status(rep->code), rep->code, NULL, NULL, rep);
    /* __builtin_trap: a finding, reported by libFuzzer with the input */
    if (doc && (doc[0] != '{' || strchr(doc, '\n')))
        __builtin_trap();
    api_free(doc);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = (const char *)data;
    api_report rep;
    api_unit *unit = NULL;
    core_code rc = api_unit_parse(text, size, &unit, &rep);
    if (rc == CORE_OK) {
        if (!unit || rep.n != 0)
            __builtin_trap();
        const core_unit *u = api_unit_core(unit);
        /* every accepted position lies on the shaft */
        double len = 0;
        for (size_t i = 0; i < u->n_sections; i++)
            len += u->sections[i].length;
        for (size_t i = 0; i < u->n_bearings; i++)
            if (!(u->bearings[i].z >= 0 && u->bearings[i].z <= len))
                __builtin_trap();
    } else {
        if (unit || rep.n == 0)
            __builtin_trap();
        check_problem(&rep);
    }
    api_request *req = NULL;
    if (api_request_parse(text, size, unit, &req, &rep) == CORE_OK) {
        if (!req || req->n_speeds == 0)
            __builtin_trap();
    } else {
        check_problem(&rep);
    }
    api_request_destroy(req);
    api_unit_destroy(unit);
    return 0;
}
