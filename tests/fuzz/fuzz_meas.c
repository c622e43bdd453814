/* tests/fuzz/fuzz_meas.c — libFuzzer target for measurement records (STYLE X4): the CSV
 * upload parser (api_measurement_parse_csv) and the JSON record parser, the two ways raw
 * plant data comes in. Every byte string must give CORE_OK or a report, never a crash, a
 * leak or UB; an accepted record must survive its own export: api_measurement_csv, parsed
 * again, gives the same channels and bit-identical samples (the export is the raw-data
 * download, so a record that cannot be read back is a finding).
 *
 * Built and run by `make fuzz` (clang; seeds in tests/fuzz/corpus/fuzz_meas). */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "api/job.h"
#include "api/measurement.h"
#include "api/problem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_refusal(const api_measurement *m, const api_report *rep)
{
    if (m || rep->n == 0)
        __builtin_trap();
    char *doc = api_problem_json(api_http_status(rep->code), rep->code, NULL, NULL, rep);
    if (doc && doc[0] != '{')
        __builtin_trap();
    api_free(doc);
}

static void check_round_trip(const api_measurement *m)
{
    char *csv = NULL;
    core_err err;
    api_report rep;
    api_measurement *b = NULL;
    core_err_clear(&err);
    if (api_measurement_csv(m, &csv, &err) != CORE_OK)
        return; /* out of memory or over the document cap: refused, not wrong */
    if (api_measurement_parse_csv(csv, strlen(csv), NULL, 0, NULL, &b, &rep) != CORE_OK)
        __builtin_trap();
    if (b->n_channels != m->n_channels || b->n_samples != m->n_samples)
        __builtin_trap();
    for (size_t k = 0; k < m->n_channels; k++) {
        if (strcmp(b->channels[k].name, m->channels[k].name) != 0)
            __builtin_trap();
        for (size_t i = 0; i < m->n_samples; i++)
            if (memcmp(&b->channels[k].samples[i], &m->channels[k].samples[i], sizeof(double)))
                __builtin_trap();
    }
    api_measurement_destroy(b);
    api_free(csv);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = (const char *)data;
    api_measurement *m = NULL;
    api_report rep;
    if (api_measurement_parse_csv(text, size, NULL, 0, NULL, &m, &rep) == CORE_OK) {
        if (!m || m->n_samples < 2 || m->n_channels < 1)
            __builtin_trap();
        check_round_trip(m);
        api_measurement_destroy(m);
    } else {
        check_refusal(m, &rep);
    }
    m = NULL;
    if (api_measurement_parse(text, size, NULL, &m, &rep) == CORE_OK) {
        check_round_trip(m);
        api_measurement_destroy(m);
    } else {
        check_refusal(m, &rep);
    }
    return 0;
}
