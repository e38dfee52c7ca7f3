#!/usr/bin/env bash
# ctest bench_compare_smoke: runs scripts/bench/bench-compare.sh --smoke (one call per case, tiny T)
# with the given transmomo-bench-compare binary and checks that its stdout is one JSON object
# with every key (bench/reference/check_compare_json.py) and that --markdown renders it. It
# checks the harness, not the speed. Needs Debian's python3-torch (scripts/ci/install-deps.sh);
# fails without it.
# Usage: bench/compare_smoke_test.sh PATH/TO/transmomo-bench-compare
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:?usage: compare_smoke_test.sh BIN}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$root/scripts/bench/bench-compare.sh" --smoke --bin "$bin" --json "$tmp/saved.json" > "$tmp/stdout.json"
python3 "$root/bench/reference/check_compare_json.py" "$tmp/stdout.json"
cmp -s "$tmp/stdout.json" "$tmp/saved.json" || { echo "--json file differs from stdout" >&2; exit 1; }
python3 "$root/bench/reference/compare_report.py" markdown "$tmp/saved.json" > "$tmp/table.md"
grep -q '^| retarget T=64, batch 1, threads 1 |' "$tmp/table.md" ||
  { echo "markdown table lacks the T=64 row:" >&2; cat "$tmp/table.md" >&2; exit 1; }
grep -q 'training step' "$tmp/table.md" || { echo "markdown table lacks the training step" >&2; exit 1; }
echo "bench_compare_smoke: ok"
