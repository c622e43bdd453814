/* api/synth.h — synthetic measurement records from known bearing loads (issue 7 "Test
 * data"): spoke strains of equally spaced pin-jointed bracket spokes with pre-load offsets,
 * thermal drift (read also by a temperature-compensation gauge), 50 Hz pick-up and noise.
 * Pure: fills memory, no I/O; used by tests and the benchmark.
 *
 * Forward model (independent of core/measure.c): n spokes of axial stiffness E A / L at
 * phi_i = phi_0 + 2 pi i / n, inclined beta to the bearing plane, hold a rigid hub. The hub
 * stiffness is (n E A cos^2 beta / (2 L)) I, so a load F shortens spoke i by
 * cos(beta) (u . e_i) and
 *   eps_i = -(2 / (n E A cos beta)) (F . e_i)          (n >= 3, equally spaced).
 * Apparent strain (A eq 3) = eps_i + p_i + theta(t) + mains + noise, with
 *   p_i      = preload (1 + 0.6 cos(phi_i - 0.7) + 0.3 sin(1.7 i + 0.3)) (an off-centre hub
 *              and scatter; 0 when preload = 0),
 *   theta(t) = thermal0 + thermal_drift t (the compensation gauge reads theta(t) only),
 *   mains    = mains_strain sin(2 pi mains_hz t + 0.2 + 0.5 i),
 *   noise    = noise_strain u, u uniform in [-1, 1] from a seeded LCG (reproducible).
 * Loads: F(t) = (mean_x, mean_y) + sum_k Re((X_k, Y_k) e^{i 2 pi f_k t}); a standstill
 * record has F = 0 and theta = thermal0. */
#ifndef API_SYNTH_H
#define API_SYNTH_H

#include <complex.h>
#include <stddef.h>

#include "api/measurement.h"
#include "core/err.h"

#define API_SYNTH_TONES 8

typedef struct api_synth_tone {
    double freq_hz;
    double complex x, y; /* complex amplitudes, N: f(t) = Re(x e^{i 2 pi f t}) */
} api_synth_tone;

typedef struct api_synth_bracket {
    char bearing[64];  /* the unit's bearing the bracket holds */
    char prefix[16];   /* channel names prefix + index ("u" -> "u0", "u1", ...) */
    size_t n_spokes;   /* >= 3 */
    double angle0_deg; /* phi_0 */
    double inclination_deg;
    double e, area;        /* Pa, m^2 */
    double mean_x, mean_y; /* static load, N */
    size_t n_tones;
    api_synth_tone tones[API_SYNTH_TONES];
    double preload;                 /* strain scale of the pre-load offsets */
    double thermal0, thermal_drift; /* strain, strain/s */
    int temp_channel;               /* 1: add a "<prefix>t" temperature_strain channel */
    double mains_hz, mains_strain;
    double noise_strain;
    unsigned long seed;
} api_synth_bracket;

/* A record of n samples at fs Hz (speed_rpm, excitation: metadata, NAN excitation = none) of
 * the brackets br[0..n_br) (standstill 1: no load, constant thermal strain — a pre-load
 * reference). CORE_OK and *out (api_measurement_destroy), else CORE_E_INVALID (bad spec),
 * CORE_E_LIMIT (more than API_MAX_CHANNELS channels), CORE_E_NOMEM. */
core_code api_synth_record(const char *title,
                           double fs,
                           size_t n,
                           double speed_rpm,
                           double excitation,
                           const api_synth_bracket *br,
                           size_t n_br,
                           int standstill,
                           api_measurement **out,
                           core_err *err);

#endif
