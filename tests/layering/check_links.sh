#!/bin/sh
# check_links.sh LINK_TXT FORBIDDEN_REGEX: fails when the link line CMake wrote for a binary
# (its CMakeFiles/<target>.dir/link.txt) names a library matching FORBIDDEN_REGEX (grep -E).
# The layering tests use it: the server links no training, mocap or evaluation library, the
# client no LibTorch.
set -eu
link_txt=$1
forbidden=$2
if [ ! -s "$link_txt" ]; then
  echo "no link line at $link_txt" >&2
  exit 1
fi
found=$(tr ' ' '\n' < "$link_txt" | grep -E "$forbidden" || true)
if [ -n "$found" ]; then
  echo "$link_txt links what it must not:" >&2
  echo "$found" >&2
  exit 1
fi
echo "$(basename "$(dirname "$link_txt")" .dir) links nothing matching $forbidden"
