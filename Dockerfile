# transmomo-server image: multi-stage on Debian 12.
#   build stage: the -dev packages and the same CMake build as CI (scripts/ci/build.sh);
#   runtime stage: the shared libraries the binaries load and nothing else, the server, the
#   client and the shipped model,
#   a non-root user, thread settings from the CPU limit, and a health check.
# Build: podman build --target runtime -t transmomo . (or docker build); run:
#   podman run -p 50051:50051 -p 9464:9464 transmomo. The "training" stage adds transmomo-train.
# CI builds and runs this file with podman: scripts/ci/container-test.sh.
FROM debian:12 AS build
WORKDIR /src
# The libraries the base image has, before anything is installed: the runtime stage (the same
# base) needs none of them copied.
RUN find /usr/lib /usr/lib64 /usr/local/lib \( -name '*.so' -o -name '*.so.*' \) \
      -exec readlink -f {} \; 2>/dev/null | sort -u > /base-libraries.txt
COPY scripts/ci/install-deps.sh scripts/ci/install-deps.sh
RUN scripts/ci/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
COPY . .
# TARGETS: the runtime stage needs transmomo-server and transmomo; the training stage also
# transmomo-train (CI builds only the runtime, with --build-arg TARGETS="transmomo-server transmomo").
ARG TARGETS="transmomo-server transmomo transmomo-train"
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTRANSMOMO_BUILD_TESTS=OFF \
      -DTRANSMOMO_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" --target ${TARGETS} \
 && deploy/collect-runtime-libs.sh /runtime-libraries /base-libraries.txt \
      $(for t in ${TARGETS}; do echo "build/bin/$t"; done)

# The runtime: the base, CA certificates, and exactly the shared libraries the binaries load
# (their ldd closure, deploy/collect-runtime-libs.sh), not the package closure of libtorch1.13,
# whose dependencies bring GTK, GDAL, GStreamer and codec data that nothing here loads.
FROM debian:12 AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /var/lib/transmomo --create-home transmomo
COPY --from=build /runtime-libraries/ /
COPY --from=build /src/build/bin/transmomo-server /src/build/bin/transmomo /usr/local/bin/
# Every library resolves (a missing one fails the build, not the first start).
RUN ldconfig && ! ldd /usr/local/bin/transmomo-server /usr/local/bin/transmomo | grep "not found"
COPY --from=build /src/model/weights/transmomo.safetensors /opt/transmomo/transmomo.safetensors
COPY deploy/entrypoint.sh /usr/local/bin/transmomo-entrypoint
ENV TRANSMOMO_MODEL=/opt/transmomo/transmomo.safetensors
USER transmomo
WORKDIR /var/lib/transmomo
EXPOSE 50051 9464
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s \
  CMD ["transmomo", "--server", "127.0.0.1:50051", "--deadline_ms", "2000", "health"]
ENTRYPOINT ["/usr/local/bin/transmomo-entrypoint"]
CMD ["--listen", "0.0.0.0:50051", "--store", "sqlite:/var/lib/transmomo/transmomo-profiles.db", "--insecure-no-auth"]

# Training image (deploy/training-job.yaml): the runtime plus transmomo-train.
FROM runtime AS training
COPY --from=build /src/build/bin/transmomo-train /usr/local/bin/
RUN ! ldd /usr/local/bin/transmomo-train | grep "not found"
ENTRYPOINT []
CMD ["transmomo-train", "--help"]
