#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run.
# Idempotent; needs root (or sudo).
# Usage: scripts/ci/install-deps.sh          everything: build, tests, CI checks (fuzzing, container)
#        scripts/ci/install-deps.sh --build  only what compiling the project needs (the Dockerfile's
#                                         build stage)
set -euo pipefail

build_packages=(
  build-essential cmake pkg-config git ca-certificates
  libtorch-dev
  libopenblas0-openmp          # without it LibTorch runs on the reference BLAS (10x slower)
  libdnnl-dev                  # oneDNN's sgemm for the inference fast path (model/time_major_network.cc)
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
  libopencv-dev libabsl-dev libspdlog-dev nlohmann-json3-dev libsqlite3-dev
  libhiredis-dev               # the shared actor-profile store (--store redis:HOST:PORT)
  prometheus-cpp-dev           # the metric families of /metrics
  libmicrohttpd-dev            # the /metrics HTTP endpoint (--metrics_port)
  libgloo-dev                  # c10d ProcessGroupGloo headers (data-parallel training)
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev                   # BM_RenderFrameLibpng: the packaged PNG encoder beside ours
  zlib1g-dev                   # zip archives of OpenPose frame files (formats/zip_archive.h)
)
check_packages=(
  redis-server                 # tests and the scale-out check run a real Redis
  openssl                      # TLS tests make throw-away certificates
  python3                      # scripts (free ports, small checks)
  python3-grpcio python3-protobuf  # the Python client (client/python) and its test
  python3-pip python3-setuptools python3-wheel  # its wheel, built and installed offline
  python3-numpy python3-pil    # the ComfyUI node pack's IMAGE batches (client/comfyui), with torch
  python3-torch                # the eager-PyTorch reference of scripts/bench/bench-compare.sh (ctest bench_compare_smoke)
  clang-14 libclang-rt-14-dev  # libFuzzer targets (-DTRANSMOMO_FUZZ=ON, scripts/ci/fuzz.sh)
  podman buildah debootstrap runc  # CI builds and runs the Dockerfile (scripts/ci/container-test.sh)
)

packages=("${build_packages[@]}")
case "${1:-}" in
  --build) ;;
  "") packages+=("${check_packages[@]}") ;;
  *) echo "install-deps: unknown argument '$1' (use --build or nothing)" >&2; exit 2 ;;
esac

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
