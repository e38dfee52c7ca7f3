#!/usr/bin/env bash
# The Python client as a user installs it, then its tests (ctest: python_client):
#   1. the transmomo-client wheel built offline from a copy of client/python with Debian's pip,
#      setuptools and wheel (protoc and gRPC's Python plugin generate the stubs then);
#   2. installed with --no-deps --no-index into a clean folder (grpcio and protobuf are Debian's);
#   3. "import transmomo_client" from another directory, with only that folder added;
#   4. client/python/tests and the ComfyUI node pack's tests (client/comfyui/tests) against a
#      real server, importing the installed package.
# Usage: scripts/ci/python-wheel-test.sh [WORK_DIR]   (default: a temporary folder)
# Environment: TRANSMOMO_CLIENT_PYTHON (default /usr/bin/python3), and what the tests read
# (TRANSMOMO_SERVER, TRANSMOMO_CLI, TRANSMOMO_DATA, ...; client/python/tests/test_client.py).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
python="${TRANSMOMO_CLIENT_PYTHON:-/usr/bin/python3}"
work="${1:-$(mktemp -d -t transmomo-wheel-XXXXXX)}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
rm -rf "$work/src" "$work/dist" "$work/site"
# A copy: building leaves build/ and *.egg-info beside the sources.
cp -r "$root/client/python" "$work/src"
export PIP_ROOT_USER_ACTION=ignore PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1
TRANSMOMO_PROTO_DIR="$root/proto" "$python" -m pip wheel --quiet --no-deps --no-index \
  --no-build-isolation -w "$work/dist" "$work/src"
wheel=("$work"/dist/transmomo_client-*.whl)
"$python" -m pip install --quiet --no-deps --no-index --target "$work/site" "${wheel[0]}"
echo "python-wheel-test: built and installed $(basename "${wheel[0]}") into $work/site"
cd /
PYTHONPATH="$work/site" "$python" -c \
  'import transmomo_client, transmomo.v1.retargeter_pb2 as pb2; print("python-wheel-test: import transmomo_client:", transmomo_client.__file__)'
export PYTHONPATH="$work/site"
"$python" -m unittest discover -s "$root/client/python/tests" -v
"$python" -m unittest discover -s "$root/client/comfyui/tests" -v
