# docker/Dockerfile — hydrorotor on Debian 12. Build from the repository root:
#   docker build -f docker/Dockerfile -t hydrorotor .
#   docker run -p 8080:8080 -v hydrorotor-data:/srv/hydrorotor/var hydrorotor
# It listens on 0.0.0.0, so it starts only once a token exists (README "Access control and
# TLS"); make the first one in the volume, the token is the last line printed:
#   docker run --rm -v hydrorotor-data:/srv/hydrorotor/var hydrorotor \
#       ./build/hydrorotor token create --db var/hydrorotor.db --role admin --name ops
FROM debian:12-slim
WORKDIR /srv/hydrorotor
COPY . .
RUN sh scripts/bootstrap.sh build && make -j"$(nproc)" && rm -rf build/asan build/tsan
# BLAS single-threaded: the worker pool already uses the cores (STYLE T5).
ENV OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
EXPOSE 8080
CMD ["./build/hydrorotor", "serve", "--db", "var/hydrorotor.db", "--listen", "0.0.0.0:8080", \
     "--examples", "examples"]
