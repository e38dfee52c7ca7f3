#!/usr/bin/env bash
# The test command of the README: installs what is missing, builds, runs every test with ctest.
# Tests that read real data use TRANSMOMO_DATA (default ../shared/data) and skip without it.
set -euo pipefail
cd "$(dirname "$0")/../.."
scripts/ci/install-deps.sh
scripts/ci/build.sh
export TRANSMOMO_DATA="${TRANSMOMO_DATA:-$(pwd)/../shared/data}"
ctest --test-dir build --output-on-failure -j"$(nproc)"
