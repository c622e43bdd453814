# docker/Dockerfile — hydrorotor on Debian 12. Build from the repository root:
#   docker build -f docker/Dockerfile -t hydrorotor .
#   docker run -p 8080:8080 -v hydrorotor-data:/srv/hydrorotor/var hydrorotor
FROM debian:12-slim
WORKDIR /srv/hydrorotor
COPY . .
RUN sh scripts/bootstrap.sh build && make -j"$(nproc)" && rm -rf build/asan build/tsan
# BLAS single-threaded: the worker pool already uses the cores (STYLE T5).
ENV OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
EXPOSE 8080
CMD ["./build/hydrorotor", "serve", "--db", "var/hydrorotor.db", "--listen", "0.0.0.0:8080", \
     "--examples", "examples"]
