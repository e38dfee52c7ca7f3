#!/usr/bin/env bash
# Validates deploy/*.yaml offline (schemas from npm kubernetes-models; installs it into
# build/manifest-validator on first use). Exit 0 when every manifest is valid.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
tool="$root/build/manifest-validator"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
if [ ! -d "$tool/node_modules/kubernetes-models" ]; then
  mkdir -p "$tool"
  (cd "$tool" && npm init -y >/dev/null && \
   npm install --silent --no-audit --no-fund kubernetes-models@5 @kubernetes-models/validate js-yaml >/dev/null)
fi
cp "$root/scripts/deploy/validate-manifests.mjs" "$tool/validate.mjs"
node "$tool/validate.mjs" "$root/deploy"
