-- 0002_measurement_data.sql — measurement samples stored compactly (STYLE D2: forward-only).
-- One row per channel: its samples as a BLOB of little-endian IEEE 754 float32 values
-- (4 bytes per sample; a logger's 16–24-bit ADC needs no more). The channel descriptions
-- (kind, bearing, angles, calibration) stay in measurements.meta, the record's JSON without
-- samples; the summary columns serve the list without parsing it.

ALTER TABLE measurements ADD COLUMN n_channels INTEGER NOT NULL DEFAULT 0;
ALTER TABLE measurements ADD COLUMN n_samples INTEGER NOT NULL DEFAULT 0;
ALTER TABLE measurements ADD COLUMN sample_rate_hz REAL;

CREATE TABLE measurement_channels (
    measurement_id INTEGER NOT NULL REFERENCES measurements (id) ON DELETE CASCADE,
    idx            INTEGER NOT NULL CHECK (idx >= 0),
    name           TEXT    NOT NULL,
    kind           TEXT    NOT NULL,
    data           BLOB    NOT NULL,
    PRIMARY KEY (measurement_id, idx)
);
