/* api/limits.h — every hard cap on user-controlled sizes (STYLE O6), with the memory it
 * implies. Requests beyond a cap are refused (body bytes: 413; everything else: 422 with a
 * JSON Pointer to the offending array), never truncated.
 * (API_MAX_ERRORS, the entries of one problem document, lives with it in api/report.h.) */
#ifndef API_LIMITS_H
#define API_LIMITS_H

/* Request body (unit or analysis request), bytes: the server's default body cap (413 beyond
 * it); api_json_parse refuses longer input with API_E_TOO_LARGE, so the CLI is capped too.
 * cJSON spends one 64-byte item per JSON value (LP64) plus a copy of each string: "[0,0,..."
 * is 2 bytes per value, so an 8 MiB body costs at most ~256 MiB of tree while it is read;
 * a real unit (every cap below at its maximum, 256-row speed tables) is ~170k values, ~11 MiB.
 * The per-array caps below are checked before anything of ours is allocated per entry. */
#define API_MAX_BODY_BYTES (8u * 1024u * 1024u)

/* Finite-element nodes of one model (shaft elements + 1, plus one per component position
 * that falls between element ends, plus generator and turbine). What is linear in the mesh
 * may use them all (issue 12; every row with API_AN_BANDED, api/analysis.c; the measurement
 * analyses and pull_separation never touch the model's matrices; bearing_coefficients,
 * model_comparison and calibrate solve stationary points and 1x responses on the band; ucs
 * by band Cholesky and Lanczos, core/ucs_band.c: ~n (8 modes + 64) complex basis, 13 MiB at
 * 8448 DOFs and 4 modes; design_report runs those): modal and campbell on the banded
 * eigen-solver keep M, C, G, K
 * in band storage, (2 kd + 1) n_dof doubles each (kd <= 9 + 2 per extra support on a node):
 * ~2.5 MiB per matrix at 8448 DOFs, the Krylov basis ~2 x 16900 x 90 doubles = 24 MiB; the
 * unbalance response solves its band system by zgbtrf (O(n kd) memory, core/unbalance.c), and
 * frf by zgbsv on the same band-ordered matrices (core/frf.c: ~n kd^2 flops a frequency: 0.67 ms
 * at 2052 DOFs in make bench, ~3 ms at 8448, so API_MAX_FRF_FREQUENCIES stay well under a
 * minute; supports do not widen its band);
 * static beyond 1024 DOFs factors its band tangent by dgbtrf per Newton iteration
 * (core/static.h CORE_STATIC_DENSE_MAX_DOF, O(n kd) memory); the reduction (Guyan / IRS) and
 * the transient and bifurcation on the reduced model factor K_ii by dgbtrf and reduce every
 * matrix by band products beyond 1024 DOFs (core/reduce.h CORE_REDUCE_DENSE_MAX_DOF): T is
 * n_dof x n_master doubles, 1.6 MiB for 24 masters at 8448 DOFs. */
#define API_MAX_NODES 2112

/* Nodes of a model for the requests that keep dense n_dof x n_dof storage because their cost
 * is inherently super-linear in the mesh (issue 12, docs/eigen_banded.md "Which analysis
 * takes which mesh"): n_dof = 4 * nodes = 1024; one dense real n_dof^2 matrix is 8 MiB, the
 * first-order pencil (2 n_dof)^2 is 32 MiB per matrix, and dggev with A, B, VR and work needs
 * ~4 of them: ~130 MiB per job. api/job.c refuses larger meshes with 422 at /shaft/sections
 * naming this cap and what to use instead (api_analysis_large_mesh). Which and why:
 *  - modal and campbell with "solver": "dense": every root of the state matrix, O(n^3)
 *    (dgeev/dggev); "auto" or "banded" find the lowest modes on band storage;
 *  - transient and bifurcation with "model": "full": explicit integration of every DOF with a
 *    dense right-hand side (n_dof^2 per evaluation) and a stable step that falls with the
 *    highest mode, ~ the element length squared; "model": "reduced" keeps only the n_master
 *    system (band storage beyond core/reduce.h's CORE_REDUCE_DENSE_MAX_DOF);
 *  - sweep: each point's stability (max_real, "stable") needs every root of the state matrix,
 *    not the lowest few, at every grid point; modal, campbell or static at the points of
 *    interest take the mesh.
 * core's AUTO fallback to dense (CORE_EIG_FALLBACK_MAX_DOF) is the same size. */
#define API_MAX_DENSE_NODES 256

/* A Campbell sweep keeps every speed's modes with shapes: speeds x (modes + 4) x n_dof
 * complex values (16 B, core/campbell.h); at most this many bytes (api/job.c, 422 at
 * /speed_rpm): 101 speeds x 12 modes x 8448 DOFs is 164 MiB. */
#define API_MAX_CAMPBELL_BYTES (512u * 1024u * 1024u)

/* One chunk's results as a blob (api/chunk_blob.h, api_job_save_chunk): at most this many
 * bytes. The largest is a one-chunk Campbell sweep: its shape store (API_MAX_CAMPBELL_BYTES)
 * plus the node whirl ratios (n_nodes ~ n_dof / 4 doubles a mode, 1/8 more), ~576 MiB. */
#define API_MAX_CHUNK_BLOB_BYTES ((size_t)1 << 30)

/* Shaft sections: a ROSS rotor (api/ross_import.c) has one section per element, often 50 to 100,
 * and a tapered element becomes four; the mesh stays within API_MAX_NODES whatever this is (every
 * section is at least one element of API_MAX_ELEMENTS). core_section is 56 B: 10.5 KiB. */
#define API_MAX_SECTIONS 192
#define API_MAX_BODIES   32 /* rigid bodies; core_rigid_body is ~110 B: 3.5 KiB */
#define API_MAX_BEARINGS 32 /* bearings; core_bearing is ~190 B: 6 KiB */

/* Shaft elements of one section and of the whole shaft. The total keeps the node count
 * within API_MAX_NODES even when every body, bearing, the generator and the turbine add a
 * node of their own: API_MAX_ELEMENTS + 1 + API_MAX_BODIES + API_MAX_BEARINGS + 2 <=
 * API_MAX_NODES. */
#define API_MAX_ELEMENTS_PER_SECTION 2000
#define API_MAX_ELEMENTS             (API_MAX_NODES - 3 - API_MAX_BODIES - API_MAX_BEARINGS)

/* Rows of one bearing's speed_table; core_bearing_coef is 104 B: 26 KiB per bearing, 832 KiB
 * for API_MAX_BEARINGS tables. */
#define API_MAX_SPEED_TABLE 256

#define API_MAX_MATERIALS 64 /* entries of "materials" (kept on the stack while parsing) */

/* Speeds of one request (Campbell, unbalance response): two doubles each in the request
 * (16 KiB), and per speed one eigen-solution of the job (modes x nodes complex shapes, which
 * the job keeps only for the reported modes): with API_MAX_MODES 100 and 1001 speeds a
 * Campbell result holds ~5 doubles per mode and speed, ~4 MiB (the sweep's own shape store is
 * capped by API_MAX_CAMPBELL_BYTES). */
#define API_MAX_SPEEDS 1001

/* Modes reported per speed (modal, campbell). Each reported modal shape is
 * API_MAX_NODES * 4 complex values = 132 KiB. */
#define API_MAX_MODES 100

/* Design-review analyses (api/analysis/design/design_int.h). ucs: each stiffness is one dense
 * complex generalized eigenproblem of the condensed DOFs below 56 DOFs (zggev, ~30 n^3 flops),
 * beyond that a band Cholesky and a Lanczos basis of at most 8 modes + 64 vectors
 * (core/ucs_band.c, O(n kd^2 + n m^2): 61 stiffnesses in 3.4 s at 2000 elements, 0.9 s at
 * 512), so 201 log steps bound a job to a minute; frf: each frequency is one band complex LU
 * (core/frf.c) and keeps one complex value per output (16 B x 16 outputs). */
#define API_MAX_UCS_STIFFNESSES 201
#define API_MAX_FRF_FREQUENCIES 10001
#define API_MAX_FRF_OUTPUTS     16
/* design_report "source" (the input named in the report's heading): one line of text, stored
 * inline in the request. */
#define API_MAX_REPORT_SOURCE 200

/* API_MAX_ORDERS (api/request.h, 16): excitation orders are stored inline in api_request
 * (128 B); each adds one crossing search per tracked mode and speed interval, no memory. */

/* Bytes of a unit's free-text "description" (kept only in the stored JSON). */
#define API_MAX_DESCRIPTION 4096

#define API_MAX_BLADES 1000 /* turbine blade count (an integer sanity bound, no memory) */

/* Bytes of a JSON Pointer the api reports or reads back (api/json_check.h; a sweep's
 * parameter pointers, shown again by api/plot/sweep.c): == sizeof(core_err.where). */
#define API_PTR_MAX 96

/* A sweep's grid points (201 x 201) and the lowest frequencies kept per point
 * (api/analysis/sweep/sweep_int.h): the result holds every point, so its plots (api/plot/sweep.c)
 * size their grids and frequency lines by the same caps. */
#define API_SWEEP_MAX_POINTS 40401
#define API_SWEEP_MAX_MODES  16

/* Top of a Campbell plot's frequency axis (?fmax_hz=, api/plot.h): 100 kHz is far above any
 * rotor mode of a hydropower unit; a bound keeps the axis arithmetic and tick count sane. */
#define API_PLOT_MAX_FMAX_HZ 1e5

/* Rotor speed of a request, rpm (speed_rpm and its ranges): far above any machine (hydro
 * units run at 50..1500 rpm, turbomachinery below 10^5), low enough that speed^2 times any
 * admissible mass stays finite (1e308 rpm gave a non-finite system and a 500). */
#define API_MAX_SPEED_RPM 1e6

/* Estimated floating-point work of one job (api/cost.h): 1e13 is about an hour of one core
 * at a few GFLOP/s, 300x the bifurcation benchmark (bench/bench_bifurcation.c); requests
 * over it are refused at POST with the members that multiply it. serve --job-timeout is the
 * wall-clock backstop for what the estimate misses. */
#define API_MAX_JOB_WORK 1e13

/* Magnitude of one measured sample: records are stored as float32 (server/db_measurements.c),
 * where a larger value becomes infinity and breaks every export and analysis of the record;
 * FLT_MAX (<float.h>), 3.4028235e38. Refused at upload with the sample's pointer. */
#define API_MAX_SAMPLE_ABS 3.4028234663852886e38

/* ---- what one analysis request may ask (each refused with 422 at its pointer beyond) ---- */

/* Campbell "orders": excitation lines, each one crossing search per mode and track. */
#define API_MAX_ORDERS 16
/* unbalance_response "nodes": reported points (a response curve each, n_speeds x 4 values). */
#define API_MAX_POINTS 64
/* static "continuation_steps": load steps of the continuation, each a Newton solve. */
#define API_MAX_CONTINUATION_STEPS 1000

/* The time analyses with rub (api/analysis/time/): transient "points" (orbits reported),
 * "output_points" (samples per point: 16 x 100000 x 4 doubles = 51 MiB at most), "sections"
 * (integration sections of a run-up), "revolutions" / "transient_revolutions" (work, not
 * memory: bounded by the job timeout), iterated-IRS passes, and master entries. */
#define API_RUB_MAX_POINTS      16
#define API_RUB_MAX_OUTPUT      100000
#define API_RUB_MAX_SECTIONS    10000
#define API_RUB_MAX_REVOLUTIONS 1.0e6
#define API_RUB_MAX_ITERATIONS  100
#define API_RUB_MAX_MASTERS     1024

/* sweep: parameters (a map is two-dimensional), values per parameter (1001^2 grid points at
 * most, each a static or modal analysis), bearing loads kept per point, and pointers moved
 * together per parameter. */
#define API_SWEEP_MAX_PARAMS   2
#define API_SWEEP_MAX_VALUES   1001
#define API_SWEEP_MAX_BEARINGS 16
#define API_SWEEP_MAX_LINKED   4

/* ---- measurement records ------------------------------------------------------------------ */

/* Channels of one record, and samples of one record over all its channels: 128 MiB as
 * doubles, 64 MiB stored as float32. */
#define API_MAX_CHANNELS    64
#define API_MAX_MEAS_VALUES (16u * 1024u * 1024u)
/* CSV upload, bytes (413 beyond): a 10-minute 18-channel record at 1 kHz is ~130 MB. The CSV
 * parser builds no tree: it costs the text plus 8 bytes per sample. JSON records stay within
 * API_MAX_BODY_BYTES (a cJSON tree costs ~64 bytes per value). */
#define API_MAX_MEAS_CSV_BYTES (192u * 1024u * 1024u)

#endif
