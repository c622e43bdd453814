/* bench/bench_csv.c — CSV exports against their size (issue 11): a transient result of
 * 12 500 .. 100 000 output points (4 series columns, 2 reported points) and a spectrum of as
 * many lines (4 channels) through api_result_csv, the HTTP handler's call. The time of each
 * doubling is printed as a ratio: ~2 is linear, ~4 quadratic (the writers used to index cJSON
 * arrays in the row loop; 100 000 points took 88.6 s). Values are small integers so that the
 * largest table stays under the 16 MiB document cap. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "bench/bench.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* An array of n numbers (i * scale) % 97 under key of obj. */
static void add_series(cJSON *obj, const char *key, size_t n, size_t scale)
{
    cJSON *a = cJSON_AddArrayToObject(obj, key);
    for (size_t i = 0; a && i < n; i++)
        cJSON_AddItemToArray(a, cJSON_CreateNumber((double)((i * scale) % 97)));
}

/* The result JSON of a transient (type 0) or spectrum (type 1) with n rows. */
static char *result_text(int spectrum, size_t n)
{
    cJSON *root = cJSON_CreateObject();
    if (spectrum) {
        cJSON_AddNumberToObject(root, "df_hz", 0.5);
        cJSON *sp = cJSON_AddArrayToObject(root, "spectra");
        for (size_t c = 0; c < 4; c++) {
            cJSON *e = cJSON_CreateObject();
            char name[16];
            snprintf(name, sizeof name, "ch%zu", c);
            cJSON_AddStringToObject(e, "name", name);
            add_series(e, "amp", n, c + 1);
            cJSON_AddItemToArray(sp, e);
        }
    } else {
        static const char *const cols[] = {"t", "radius", "contact_force", "slip_speed", "whirl"};
        cJSON *se = cJSON_AddObjectToObject(root, "series");
        for (size_t c = 0; c < 5; c++)
            add_series(se, cols[c], n, c + 1);
        cJSON *pts = cJSON_AddArrayToObject(se, "points");
        for (size_t p = 0; p < 2; p++) {
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "name", p ? "runner" : "generator");
            add_series(e, "x", n, 7 + p);
            add_series(e, "y", n, 11 + p);
            cJSON_AddItemToArray(pts, e);
        }
    }
    char *text = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    return text;
}

int bench_csv(void)
{
    static const char *const types[] = {"transient", "spectrum"};
    for (int s = 0; s < 2; s++) {
        double prev = 0;
        for (size_t n = 12500; n <= 100000; n *= 2) {
            char *text = result_text(s, n), *csv = NULL;
            core_err err;
            if (!text)
                return 1;
            core_err_clear(&err);
            double t0 = now();
            core_code rc = api_result_csv(types[s], text, strlen(text), &csv, &err);
            double t = now() - t0;
            if (rc != CORE_OK) {
                printf("csv %s %zu points: %s\n", types[s], n, err.detail);
                free(text);
                return 1;
            }
            printf("csv %s %6zu rows: %8.1f ms, %5.2f MB of CSV from %5.2f MB of JSON", types[s], n,
                   1e3 * t, (double)strlen(csv) / 1e6, (double)strlen(text) / 1e6);
            if (prev > 0)
                printf(", x%.2f for twice the rows (linear ~2, quadratic ~4)", t / prev);
            printf("\n");
            prev = t;
            api_free(csv);
            cJSON_free(text);
        }
    }
    return 0;
}
