# docker/compose.yaml — one hydrorotor server, its SQLite database on a named volume.
#   GIT_DESCRIBE=$(git describe --always --dirty) docker compose -f docker/compose.yaml up --build
# Not run where this project is developed (no container daemon there); scripts/check_docker.sh
# checks that this file parses and names the Dockerfile's volume and port.
#
# One service on purpose: SQLite is one file owned by one server process. Running several
# servers behind a load balancer needs a shared database (PostgreSQL) and is another issue.
services:
  serve:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        GIT_DESCRIBE: ${GIT_DESCRIBE:-unknown}
    image: hydrorotor:latest
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - hydrorotor-data:/var/lib/hydrorotor
    restart: unless-stopped
    stop_grace_period: 30s # running jobs stop at a step boundary and are queued again
volumes:
  hydrorotor-data: {}
