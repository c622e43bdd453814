/* api/synth.c — synthetic bracket records (api/synth.h). */
#include "api/synth.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/units.h"
#include "core/mem.h"

/* uniform in [-1, 1] (Knuth's MMIX LCG; state in the caller) */
static double rnd(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return (double)((*s >> 11) & 0xfffffffffffffUL) / 2251799813685248.0 - 1.0;
}

core_code api_synth_record(const char *title,
                           double fs,
                           size_t n,
                           double speed_rpm,
                           double excitation,
                           const api_synth_bracket *br,
                           size_t n_br,
                           int standstill,
                           api_measurement **out,
                           core_err *err)
{
    *out = NULL;
    size_t nch = 0;
    if (!(fs > 0) || n < 2 || !br || n_br == 0)
        return core_err_set(err, CORE_E_INVALID, "synth", "need fs > 0, n >= 2 and a bracket");
    for (size_t b = 0; b < n_br; b++) {
        if (br[b].n_spokes < 3 || !(br[b].e > 0) || !(br[b].area > 0) ||
            br[b].n_tones > API_SYNTH_TONES || !(fabs(br[b].inclination_deg) < 90))
            return core_err_set(err, CORE_E_INVALID, "synth", "bracket %zu is not valid", b);
        nch += br[b].n_spokes + (br[b].temp_channel ? 1 : 0);
    }
    if (nch > API_MAX_CHANNELS)
        return core_err_set(err, CORE_E_LIMIT, "synth", "%zu channels (at most %d)", nch,
                            API_MAX_CHANNELS);
    api_measurement *m = core_calloc(1, sizeof *m);
    double *fx = core_malloc(n * sizeof *fx), *fy = core_malloc(n * sizeof *fy);
    core_code rc = CORE_OK;
    if (!m || !fx || !fy || !(m->channels = core_calloc(nch, sizeof *m->channels))) {
        rc = core_err_set(err, CORE_E_NOMEM, "synth", "out of memory");
        goto out;
    }
    snprintf(m->title, sizeof m->title, "%s", title ? title : "synthetic");
    m->speed_rpm = standstill ? 0 : speed_rpm;
    m->power_mw = NAN;
    m->excitation = excitation;
    m->sample_rate_hz = fs;
    m->n_samples = n;
    for (size_t b = 0; b < n_br; b++) {
        const api_synth_bracket *s = &br[b];
        double cb = cos(api_deg_to_rad(s->inclination_deg));
        double g = -2.0 / ((double)s->n_spokes * s->e * s->area * cb);
        unsigned long seed = s->seed;
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / fs;
            fx[j] = standstill ? 0 : s->mean_x;
            fy[j] = standstill ? 0 : s->mean_y;
            for (size_t k = 0; !standstill && k < s->n_tones; k++) {
                double complex e = cexp(I * api_hz_to_rad_s(s->tones[k].freq_hz) * t);
                fx[j] += creal(s->tones[k].x * e);
                fy[j] += creal(s->tones[k].y * e);
            }
        }
        for (size_t i = 0; i < s->n_spokes; i++) {
            api_channel *c = &m->channels[m->n_channels];
            c->samples = core_malloc(n * sizeof *c->samples);
            if (!c->samples) {
                rc = core_err_set(err, CORE_E_NOMEM, "synth", "out of memory");
                goto out;
            }
            m->n_channels++;
            double phi = s->angle0_deg + 360.0 * (double)i / (double)s->n_spokes;
            snprintf(c->name, sizeof c->name, "%s%zu", s->prefix, i);
            c->kind = API_CH_SPOKE_STRAIN;
            snprintf(c->bearing, sizeof c->bearing, "%s", s->bearing);
            c->angle_deg = phi;
            c->inclination_deg = s->inclination_deg;
            c->e = s->e;
            c->area = s->area;
            c->k = NAN;
            double cp = cos(api_deg_to_rad(phi)), sp = sin(api_deg_to_rad(phi));
            double pre = s->preload * (1 + 0.6 * cos(api_deg_to_rad(phi) - 0.7) +
                                       0.3 * sin(1.7 * (double)i + 0.3));
            for (size_t j = 0; j < n; j++) {
                double t = (double)j / fs;
                double th = s->thermal0 + (standstill ? 0 : s->thermal_drift * t);
                c->samples[j] = g * (fx[j] * cp + fy[j] * sp) + pre + th +
                                s->mains_strain *
                                    sin(api_hz_to_rad_s(s->mains_hz) * t + 0.2 + 0.5 * (double)i) +
                                s->noise_strain * rnd(&seed);
            }
        }
        if (s->temp_channel) {
            api_channel *c = &m->channels[m->n_channels];
            c->samples = core_malloc(n * sizeof *c->samples);
            if (!c->samples) {
                rc = core_err_set(err, CORE_E_NOMEM, "synth", "out of memory");
                goto out;
            }
            m->n_channels++;
            snprintf(c->name, sizeof c->name, "%st", s->prefix);
            c->kind = API_CH_TEMPERATURE_STRAIN;
            snprintf(c->bearing, sizeof c->bearing, "%s", s->bearing);
            c->angle_deg = NAN;
            c->e = c->area = c->k = NAN;
            for (size_t j = 0; j < n; j++)
                c->samples[j] = s->thermal0 + (standstill ? 0 : s->thermal_drift * (double)j / fs);
        }
    }
    *out = m;
    m = NULL;
out:
    api_measurement_destroy(m);
    core_free(fx);
    core_free(fy);
    return rc;
}
