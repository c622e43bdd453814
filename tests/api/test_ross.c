/* tests/api/test_ross.c — ROSS rotor import / export (api/ross_import.c, api/ross_export.c) on a
 * rotor written by hand in the layout of ROSS's Rotor.save()
 * (tests/data/ross/two_disks_tapered.json): six shaft elements of 0.25 m (steel, od 0.3 m; element
 * 2 tapers od 0.3 -> 0.4 m, id 0.05 -> 0.1 m; elements 3-5 od 0.4, id 0.1 m), Disk 0 (30 kg, Id
 * 0.2, Ip 0.35) at node 2, Disk 1 (50 kg, Id 0.4, Ip 0.7) at node 5, Bearing 0 (k 1e5 N/m) at node
 * 0, Bearing 1 (the same, given at two rotor speeds) at node 6, a zero seal at node 3 and a
 * PointMass (not mapped).
 *
 * Checked independently: positions (node n at 0.25 n m), the shaft's mass against the exact
 * volume of the frustum and the cylinders, and — with the shaft made massless — the two
 * lowest frequencies at standstill against the rigid rotor on two springs (the shaft is ~1e4
 * times stiffer than the bearings): translation and tilt of the two disks about their centre
 * of mass, det(K - w^2 M) = 0 with M = diag(m, J_cg), K = [[k1 + k2, k1 a1 + k2 a2],
 * [k1 a1 + k2 a2, k1 a1^2 + k2 a2^2]], a_i the bearings' positions from the centre of mass. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/ross.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define R_PI 3.14159265358979323846

static double arr_num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItem(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The lowest distinct frequencies (Hz) of a modal result at standstill, n of them. */
static void modal_freqs(const char *unit, double *f, int n)
{
    char *out =
        t_job_run(unit, "{\"type\": \"modal\", \"speed_rpm\": 0, \"modes\": 6}", 1, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *m;
    int k = 0;
    double last = -1;
    for (int i = 0; i < n; i++)
        f[i] = NAN;
    cJSON_ArrayForEach(m, cJSON_GetObjectItem(doc, "modes"))
    {
        double v = arr_num(m, "freq_hz");
        if (k < n && !(fabs(v - last) <= 1e-9 * v)) /* each frequency twice: x and y planes */
            f[k++] = last = v;
    }
    cJSON_Delete(doc);
    api_free(out);
}

T_TEST(ross_import_two_disks_tapered)
{
    size_t len = 0;
    char *ross = t_read_data("ross/two_disks_tapered.json", &len);
    T_CHECK(ross != NULL);
    if (!ross)
        return;
    char *unit = NULL, *warn = NULL;
    api_report rep;
    T_CHECK_EQ(api_ross_import(ross, len, &unit, &warn, &rep), CORE_OK);
    if (!unit) {
        free(ross);
        return;
    }
    cJSON *u = cJSON_Parse(unit), *w = cJSON_Parse(warn);
    /* 5 uniform elements + the taper as 4 steps */
    const cJSON *secs = cJSON_GetObjectItem(cJSON_GetObjectItem(u, "shaft"), "sections");
    T_CHECK_EQ(cJSON_GetArraySize(secs), 9);
    double mass = 0, len_sum = 0;
    const cJSON *s;
    cJSON_ArrayForEach(s, secs)
    {
        double od = arr_num(s, "outer_diameter"), id = arr_num(s, "inner_diameter");
        id = isnan(id) ? 0 : id;
        mass += 7810 * R_PI / 4 * (od * od - id * id) * arr_num(s, "length");
        len_sum += arr_num(s, "length");
    }
    double frustum = 0.25 * ((0.09 + 0.12 + 0.16) - (0.0025 + 0.005 + 0.01)) / 3;
    double want = 7810 * R_PI / 4 * (2 * 0.25 * 0.09 + frustum + 3 * 0.25 * (0.16 - 0.01));
    T_CHECK_REL(mass, want, 1e-13);
    T_CHECK_REL(len_sum, 1.5, 1e-15);
    const cJSON *bodies = cJSON_GetObjectItem(u, "rigid_bodies");
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(bodies, 0), "z"), 0.5, 1e-15);
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(bodies, 1), "z"), 1.25, 1e-15);
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(bodies, 1), "Jt"), 0.4, 0);
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(bodies, 1), "Jp"), 0.7, 0);
    const cJSON *brg = cJSON_GetObjectItem(u, "bearings");
    T_CHECK_EQ(cJSON_GetArraySize(brg), 3); /* two bearings and the seal */
    const cJSON *tab = cJSON_GetObjectItem(cJSON_GetArrayItem(brg, 1), "speed_table");
    T_CHECK_EQ(cJSON_GetArraySize(tab), 2);
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(tab, 1), "speed_rpm"), 100 * 30 / R_PI, 1e-14);
    T_CHECK_REL(arr_num(u, "rated_speed_rpm"), 1500, 1e-14);
    /* what was not mapped is listed, by pointer */
    const char *need[4] = {"/PointMass_PointMass 0", "/ShaftElement_ShaftElement 2",
                           "/SealElement_Seal 0", "/BearingElement_Bearing 1"};
    for (int i = 0; i < 4; i++) {
        int found = 0;
        const cJSON *e;
        cJSON_ArrayForEach(e, w) found |=
            strcmp(cJSON_GetObjectItem(e, "pointer")->valuestring, need[i]) == 0;
        T_CHECK(found);
    }

    /* massless shaft: the rigid rotor on two springs */
    char *u0 = malloc(strlen(unit) + 1);
    strcpy(u0, unit);
    char *p = strstr(u0, "\"rho\":7810");
    T_CHECK(p != NULL);
    if (p) {
        memmove(p + 7, p + 10, strlen(p + 10) + 1);
        memcpy(p + 6, "0", 1);
        double m1 = 30, m2 = 50, z1 = 0.5, z2 = 1.25, k = 1e5, M = m1 + m2;
        double zc = (m1 * z1 + m2 * z2) / M;
        double J = 0.2 + 0.4 + m1 * (z1 - zc) * (z1 - zc) + m2 * (z2 - zc) * (z2 - zc);
        double a1 = 0 - zc, a2 = 1.5 - zc;
        double k11 = 2 * k, k12 = k * (a1 + a2), k22 = k * (a1 * a1 + a2 * a2);
        /* (k11 - l M)(k22 - l J) - k12^2 = 0 */
        double A = M * J, B = -(k11 * J + k22 * M), C = k11 * k22 - k12 * k12;
        double l1 = (-B - sqrt(B * B - 4 * A * C)) / (2 * A),
               l2 = (-B + sqrt(B * B - 4 * A * C)) / (2 * A);
        double f[2];
        modal_freqs(u0, f, 2);
        T_CHECK_REL(f[0], sqrt(l1) / (2 * R_PI), 1e-4);
        T_CHECK_REL(f[1], sqrt(l2) / (2 * R_PI), 1e-4);
    }
    free(u0);

    /* export and import again: the same unit to rounding (frequencies with the real shaft) */
    char *back = NULL, *w2 = NULL, *unit2 = NULL, *w3 = NULL;
    T_CHECK_EQ(api_ross_export(unit, strlen(unit), &back, &w2, &rep), CORE_OK);
    if (back) {
        cJSON *b = cJSON_Parse(back);
        int n_shaft = 0;
        const cJSON *e;
        cJSON_ArrayForEach(e, b) n_shaft += strncmp(e->string, "ShaftElement_", 13) == 0;
        T_CHECK_EQ(n_shaft, 9); /* one ROSS element per mesh element */
        T_CHECK_REL(arr_num(cJSON_GetObjectItem(b, "DiskElement_Disk 1"), "n"), 8, 0);
        cJSON_Delete(b);
        T_CHECK_EQ(api_ross_import(back, strlen(back), &unit2, &w3, &rep), CORE_OK);
    }
    if (unit2) {
        double f1[3], f2[3];
        modal_freqs(unit, f1, 3);
        modal_freqs(unit2, f2, 3);
        for (int i = 0; i < 3; i++)
            T_CHECK_REL(f2[i], f1[i], 1e-10);
    }
    api_free(back);
    api_free(w2);
    api_free(unit2);
    api_free(w3);
    cJSON_Delete(u);
    cJSON_Delete(w);
    api_free(unit);
    api_free(warn);
    free(ross);
}

T_TEST(ross_import_refusals)
{
    char *unit = NULL, *warn = NULL;
    api_report rep;
    const char *bad[3][3] = {
        {"{\"parameters\": {}}", "", "no ShaftElement"},
        {"{\"ShaftElement_A\": {\"L\": 1, \"idl\": 0, \"odl\": 0.1, \"idr\": 0, \"odr\": 0.1, "
         "\"material\": {\"E\": 2e11, \"G_s\": 8e10, \"rho\": 7800}, \"n\": 0},"
         " \"DiskElement_D\": {\"n\": 4, \"m\": 1, \"Id\": 0, \"Ip\": 0}}",
         "/DiskElement_D/n", "must be a node of the shaft"},
        {"{\"ShaftElement_A\": {\"L\": -1, \"idl\": 0, \"odl\": 0.1, \"idr\": 0, \"odr\": 0.1, "
         "\"material\": {\"E\": 2e11, \"G_s\": 8e10, \"rho\": 7800}, \"n\": 0}}",
         "/ShaftElement_A", "needs L > 0"}};
    for (int i = 0; i < 3; i++) {
        T_CHECK(api_ross_import(bad[i][0], strlen(bad[i][0]), &unit, &warn, &rep) != CORE_OK);
        T_CHECK(unit == NULL && warn == NULL);
        T_CHECK(rep.n > 0 && strcmp(rep.errors[0].where, bad[i][1]) == 0 &&
                strstr(rep.errors[0].detail, bad[i][2]) != NULL);
    }
}

/* Every allocation failure of import and export ends in CORE_E_NOMEM with nothing returned
 * (ASan: nothing leaks). */
T_TEST(ross_out_of_memory)
{
    size_t len = 0;
    char *ross = t_read_data("ross/two_disks_tapered.json", &len);
    if (!ross)
        return;
    int hits = 0, done = 0;
    for (long n = 1; n < 400 && !done; n++) {
        char *unit = NULL, *warn = NULL, *back = NULL, *w2 = NULL;
        api_report rep;
        core_fault_arm(n);
        core_code rc = api_ross_import(ross, len, &unit, &warn, &rep);
        if (rc == CORE_OK)
            rc = api_ross_export(unit, strlen(unit), &back, &w2, &rep);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            hits++;
            T_CHECK_EQ(rc, CORE_E_NOMEM);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            done = 1;
        }
        T_CHECK((back == NULL) == (rc != CORE_OK));
        api_free(unit);
        api_free(warn);
        api_free(back);
        api_free(w2);
    }
    T_CHECK(hits > 0 && done);
    free(ross);
}

/* Two shaft elements with the same n are concentric layers (ROSS adds their matrices): one
 * section from the smallest inner to the largest outer diameter whose material keeps E I,
 * G A and rho A per length: here a steel core (d 0.1 m) in a mass-only sleeve (E 1e4 Pa). */
T_TEST(ross_import_layers)
{
    const char *doc =
        "{\"ShaftElement_core\": {\"L\": 0.5, \"idl\": 0, \"odl\": 0.1, \"idr\": 0, \"odr\": 0.1,"
        " \"material\": {\"name\": \"steel\", \"E\": 2e11, \"G_s\": 8e10, \"rho\": 7800}, \"n\": "
        "0},"
        " \"ShaftElement_sleeve\": {\"L\": 0.5, \"idl\": 0.1, \"odl\": 0.2, \"idr\": 0.1, \"odr\":"
        " 0.2, \"material\": {\"name\": \"hub\", \"E\": 1e4, \"G_s\": 4e3, \"rho\": 2000}, \"n\": "
        "0},"
        " \"ShaftElement_next\": {\"L\": 0.5, \"idl\": 0, \"odl\": 0.1, \"idr\": 0, \"odr\": 0.1,"
        " \"material\": {\"name\": \"steel\", \"E\": 2e11, \"G_s\": 8e10, \"rho\": 7800}, \"n\": "
        "1},"
        " \"BearingElement_a\": {\"n\": 0, \"kxx\": 1e8, \"kyy\": 1e8, \"cxx\": 0, \"cyy\": 0},"
        " \"BearingElement_b\": {\"n\": 2, \"kxx\": 1e8, \"kyy\": 1e8, \"cxx\": 0, \"cyy\": 0}}";
    char *unit = NULL, *warn = NULL;
    api_report rep;
    T_CHECK_EQ(api_ross_import(doc, strlen(doc), &unit, &warn, &rep), CORE_OK);
    cJSON *u = unit ? cJSON_Parse(unit) : NULL;
    const cJSON *secs = cJSON_GetObjectItem(cJSON_GetObjectItem(u, "shaft"), "sections");
    T_CHECK_EQ(cJSON_GetArraySize(secs), 2);
    const cJSON *s0 = cJSON_GetArrayItem(secs, 0);
    T_CHECK_REL(arr_num(s0, "outer_diameter"), 0.2, 0);
    T_CHECK(cJSON_GetObjectItem(s0, "inner_diameter") == NULL);
    const char *mn = cJSON_GetObjectItem(s0, "material")->valuestring;
    T_CHECK_STR(mn, "steel + hub");
    const cJSON *m = cJSON_GetObjectItem(cJSON_GetObjectItem(u, "materials"), mn);
    double I1 = pow(0.1, 4), I = pow(0.2, 4), A1 = 0.01, A = 0.04; /* common factors cancel */
    T_CHECK_REL(arr_num(m, "E"), (2e11 * I1 + 1e4 * (I - I1)) / I, 1e-14);
    T_CHECK_REL(arr_num(m, "G"), (8e10 * A1 + 4e3 * (A - A1)) / A, 1e-14);
    T_CHECK_REL(arr_num(m, "rho"), (7800 * A1 + 2000 * (A - A1)) / A, 1e-14);
    T_CHECK(warn && strstr(warn, "2 concentric layers at n = 0") != NULL);
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(cJSON_GetObjectItem(u, "bearings"), 1), "z"), 1.0, 0);
    cJSON_Delete(u);
    api_free(unit);
    api_free(warn);
}

/* A 100-element ROSS rotor fits (API_MAX_SECTIONS, api/limits.h): 100 sections, nodes at
 * 0.01 m steps. */
T_TEST(ross_import_hundred_elements)
{
    size_t cap = 100 * 260 + 400, o = 0;
    char *doc = malloc(cap);
    if (!doc)
        return;
    o += (size_t)snprintf(doc + o, cap - o, "{");
    for (int i = 0; i < 100; i++)
        o += (size_t)snprintf(doc + o, cap - o,
                              "\"ShaftElement_%d\": {\"L\": 0.01, \"idl\": 0, \"odl\": 0.05, "
                              "\"idr\": 0, \"odr\": 0.05, \"material\": {\"name\": \"s\", \"E\": "
                              "2e11, \"G_s\": 8e10, \"rho\": 7800}, \"n\": %d},",
                              i, i);
    snprintf(doc + o, cap - o,
             "\"BearingElement_a\": {\"n\": 0, \"kxx\": 1e7, \"kyy\": 1e7},"
             " \"BearingElement_b\": {\"n\": 100, \"kxx\": 1e7, \"kyy\": 1e7}}");
    char *unit = NULL, *warn = NULL;
    api_report rep;
    T_CHECK_EQ(api_ross_import(doc, strlen(doc), &unit, &warn, &rep), CORE_OK);
    cJSON *u = unit ? cJSON_Parse(unit) : NULL;
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(u, "shaft"), "sections")),
               100);
    T_CHECK_REL(arr_num(cJSON_GetArrayItem(cJSON_GetObjectItem(u, "bearings"), 1), "z"), 1.0,
                1e-13);
    cJSON_Delete(u);
    api_free(unit);
    api_free(warn);
    free(doc);
}
