#!/usr/bin/env bash
# Copies the shared libraries that BINARY... load (their ldd closure) into DEST, each at its
# canonical path (so that /lib -> /usr/lib stays a link in the image) under the name the
# loader finds it by, leaving out those that BASE_LIST names (the libraries the base image
# already has: the Dockerfile lists them before it installs anything). The runtime stage takes
# DEST instead of installing libtorch1.13's package closure, whose dependencies (GTK, GDAL,
# GStreamer, codecs' data, ...) bring files that no transmomo binary loads.
# Usage: deploy/collect-runtime-libs.sh DEST BASE_LIST BINARY...
#   (BASE_LIST: one canonical path per line; prints how many libraries and bytes it copied)
set -euo pipefail
dest="$1"
base_list="$2"
shift 2
missing=$(ldd "$@" | grep "not found" || true)
if [ -n "$missing" ]; then
  echo "collect-runtime-libs: unresolved libraries: $missing" >&2
  exit 1
fi
mkdir -p "$dest"
declare -A in_base
while IFS= read -r path; do in_base["$path"]=1; done <"$base_list"
count=0
bytes=0
for lib in $(ldd "$@" | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u); do
  [ -n "${in_base[$(readlink -f "$lib")]:-}" ] && continue
  dir="$(readlink -f "$(dirname "$lib")")"
  mkdir -p "$dest$dir"
  cp -L "$lib" "$dest$dir/$(basename "$lib")"
  count=$((count + 1))
  bytes=$((bytes + $(stat -c %s "$dest$dir/$(basename "$lib")")))
done
echo "collect-runtime-libs: $count libraries, $((bytes / 1000000)) MB into $dest"
