-- pg/0002_measurement_data.sql — ../0002_measurement_data.sql in PostgreSQL: one row per
-- channel, its samples as bytea of little-endian float32 (the same bytes SQLite keeps).

ALTER TABLE measurements ADD COLUMN n_channels BIGINT NOT NULL DEFAULT 0;
ALTER TABLE measurements ADD COLUMN n_samples BIGINT NOT NULL DEFAULT 0;
ALTER TABLE measurements ADD COLUMN sample_rate_hz DOUBLE PRECISION;

CREATE TABLE measurement_channels (
    measurement_id BIGINT  NOT NULL REFERENCES measurements (id) ON DELETE CASCADE,
    idx            BIGINT  NOT NULL CHECK (idx >= 0),
    name           TEXT    NOT NULL,
    kind           TEXT    NOT NULL,
    data           BYTEA   NOT NULL,
    PRIMARY KEY (measurement_id, idx)
);
