# docker/Dockerfile — hydrorotor on Debian 12 in two stages: "build" compiles with the -dev
# packages, "runtime" carries the binary, its data files and only the shared libraries it
# links, and runs as an unprivileged user. From the repository root:
#   docker build -f docker/Dockerfile --build-arg GIT_DESCRIBE="$(git describe --always --dirty)" \
#       -t hydrorotor .
#   docker run -p 127.0.0.1:8080:8080 -v hydrorotor-data:/var/lib/hydrorotor hydrorotor
# It listens on 0.0.0.0, so it starts only once an API token exists (README.md, "Access
# control and TLS"): make the first one in the volume; the token is the last line printed:
#   docker run --rm -v hydrorotor-data:/var/lib/hydrorotor hydrorotor \
#       token create --db /var/lib/hydrorotor/hydrorotor.db --role admin --name ops
# or docker/compose.yaml. No container daemon runs where this project is developed and
# tested: the image has not been built there (README.md, "Container image", says what is
# checked instead: scripts/check_docker.sh, run by CI).
ARG BASE=debian:12-slim

# ---- build ---------------------------------------------------------------------------------
FROM ${BASE} AS build
WORKDIR /src
# scripts/bootstrap.sh's "build" set: compiler, make and the -dev packages (one list for
# developers, CI and this image). Copied alone first so this layer survives source edits.
COPY scripts/bootstrap.sh scripts/bootstrap.sh
RUN sh scripts/bootstrap.sh build && rm -rf /var/lib/apt/lists/*
COPY . .
# .git is not sent to the daemon (.dockerignore): the revision comes as a build argument.
ARG GIT_DESCRIBE=unknown
RUN make -j"$(nproc)" GIT_DESCRIBE="$GIT_DESCRIBE" \
 && build/hydrorotor --version \
 && mkdir -p /out/bin /out/api \
 && cp build/hydrorotor /out/bin/ \
 && cp api/openapi.json /out/api/ \
 && cp -r web migrations examples /out/

# ---- runtime -------------------------------------------------------------------------------
FROM ${BASE} AS runtime
# The runtime packages: exactly those whose shared libraries build/hydrorotor links, one per
# line. scripts/check_docker.sh reads this list from here and fails unless every library
# `ldd build/hydrorotor` shows belongs to one of them or to what they depend on: a new
# library in the Makefile's LDLIBS is one more line here.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
        libmicrohttpd12 \
        libcjson1 \
        libsqlite3-0 \
        libfftw3-double3 \
        liblapacke \
        libopenblas0-pthread \
        libudunits2-0 \
        libsodium23 \
        libpq5 \
        libudunits2-data \
 && rm -rf /var/lib/apt/lists/*
# Unprivileged user; it owns only the database directory.
RUN useradd --system --uid 10001 --user-group --home-dir /var/lib/hydrorotor --shell /usr/sbin/nologin hydrorotor \
 && mkdir -p /var/lib/hydrorotor \
 && chown hydrorotor:hydrorotor /var/lib/hydrorotor
# bin/hydrorotor finds web/, migrations/ and api/ beside its own directory (server/main.c).
COPY --from=build /out /opt/hydrorotor
# BLAS single-threaded: the worker pool already uses the cores (STYLE T5, docs/STYLE.md).
ENV OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
USER hydrorotor
VOLUME ["/var/lib/hydrorotor"]
EXPOSE 8080
# bash is part of every Debian image; /dev/tcp spares the runtime stage an HTTP client.
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /healthz HTTP/1.0\\r\\nHost: localhost\\r\\n\\r\\n' >&3 && grep -q '\"status\":\"ok\"' <&3"]
ENTRYPOINT ["/opt/hydrorotor/bin/hydrorotor"]
# 0.0.0.0 inside the container: publish the port on the host's loopback (-p 127.0.0.1:8080:8080)
# unless the API is meant to be reachable from elsewhere.
CMD ["serve", "--db", "/var/lib/hydrorotor/hydrorotor.db", "--listen", "0.0.0.0:8080", \
     "--examples", "/opt/hydrorotor/examples"]
