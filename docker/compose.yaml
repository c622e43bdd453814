# docker/compose.yaml — hydrorotor on PostgreSQL (issue 14): the database, one HTTP front end
# (`serve --workers 0`) and two `worker` processes that share its job queue. The exact commands
# are in README.md, "Running on several machines"; in short, from the repository root:
#   export HYDROROTOR_PG_PASSWORD=$(openssl rand -hex 16)
#   GIT_DESCRIBE=$(git describe --always --dirty) docker compose -f docker/compose.yaml build
#   docker compose -f docker/compose.yaml run --rm serve token create --db postgresql:// \
#       --role admin --name ops       # the front end listens on 0.0.0.0: it needs a token
#   docker compose -f docker/compose.yaml up -d
# More workers: `docker compose -f docker/compose.yaml up -d --scale worker=4` (each names
# itself by its container's host name), or `hydrorotor worker` on other machines pointed at the
# same database.
# Not run where this project is developed (no container daemon there); scripts/check_docker.sh
# checks this file's shape: the services, the database volume, the healthchecks, the URLs.
#
# Every hydrorotor process reaches the database through libpq's PG* variables and the bare URL
# `postgresql://`, so the password is in no command line.
x-hydrorotor: &hydrorotor
  build:
    context: ..
    dockerfile: docker/Dockerfile
    args:
      GIT_DESCRIBE: ${GIT_DESCRIBE:-unknown}
  image: hydrorotor:latest
  environment:
    PGHOST: db
    PGPORT: "5432"
    PGUSER: hydrorotor
    PGDATABASE: hydrorotor
    PGPASSWORD: ${HYDROROTOR_PG_PASSWORD:?set HYDROROTOR_PG_PASSWORD (README.md, Running on several machines)}
  depends_on:
    db:
      condition: service_healthy
  restart: unless-stopped
  stop_grace_period: 30s # running jobs stop at a step boundary and go back to the queue

services:
  db:
    image: postgres:15
    environment:
      POSTGRES_USER: hydrorotor
      POSTGRES_DB: hydrorotor
      POSTGRES_PASSWORD: ${HYDROROTOR_PG_PASSWORD:?set HYDROROTOR_PG_PASSWORD}
    volumes:
      - hydrorotor-pg:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "hydrorotor", "-d", "hydrorotor"]
      interval: 5s
      timeout: 5s
      retries: 12
    restart: unless-stopped

  # HTTP only: submissions, results, /metrics (queue depth, workers seen, expired leases). The
  # image's HEALTHCHECK (GET /healthz, 503 while the database is unreachable) applies.
  serve:
    <<: *hydrorotor
    command: ["serve", "--db", "postgresql://", "--workers", "0", "--listen", "0.0.0.0:8080",
              "--examples", "/opt/hydrorotor/examples"]
    ports:
      - "127.0.0.1:8080:8080"

  # No HTTP port, so not the image's /healthz check: a worker shows up in serve's /metrics
  # (hydrorotor_workers_seen) while it heartbeats, and is restarted when it exits.
  worker:
    <<: *hydrorotor
    command: ["worker", "--db", "postgresql://", "--threads", "2"]
    deploy:
      replicas: 2
    healthcheck:
      disable: true

volumes:
  hydrorotor-pg: {}
