#!/usr/bin/env bash
# Configures and builds into build/ (executables in build/bin/): every target, or only the
# targets named (e.g. scripts/ci/build.sh transmomo-server transmomo).
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
if [ $# -gt 0 ]; then
  cmake --build build -j"$(nproc)" --target "$@"
else
  cmake --build build -j"$(nproc)"
fi
