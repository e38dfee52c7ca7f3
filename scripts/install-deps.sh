#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run.
# Idempotent; needs root (or sudo). Usage: scripts/install-deps.sh
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
  libtorch-dev
  libopenblas0-openmp          # without it LibTorch runs on the reference BLAS (10x slower)
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
  libopencv-dev libabsl-dev libspdlog-dev nlohmann-json3-dev libsqlite3-dev
  libhiredis-dev redis-server  # the shared actor-profile store (--store redis:HOST:PORT)
  libgloo-dev                  # c10d ProcessGroupGloo headers (data-parallel training)
  libgtest-dev libgmock-dev libbenchmark-dev
  openssl
  python3                      # scripts (free ports, small checks)
)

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
