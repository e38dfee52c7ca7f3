#!/usr/bin/env python3
# Checks one scripts/bench/bench-compare.sh JSON object (a file, or "-" for stdin): it parses, every
# section and key is there for every T and thread count the run was given (settings.flags),
# every time and ratio is a finite positive number, both sides built the same network (the
# parameter counts of model-reference.md §2) and mapped the same LibTorch/oneDNN/BLAS files.
# Exit status 0 when all holds; otherwise the problems on stderr and status 1. Stdlib only.
import json
import math
import sys

EXPECTED_PARAMETERS = {"autoencoder": 1513365, "discriminator": 163233}
TIMING = ("median_ms", "min_ms", "reps")
problems = []


def get(obj, path):
    cur = obj
    for key in path:
        if not isinstance(cur, dict) or key not in cur:
            problems.append("missing: " + ".".join(path))
            return None
        cur = cur[key]
    return cur


def positive(obj, path):
    value = get(obj, path)
    if value is not None and not (isinstance(value, (int, float)) and not isinstance(value, bool)
                                  and math.isfinite(value) and value > 0):
        problems.append("not a finite positive number: %s = %r" % (".".join(path), value))


def timing(obj, path, extra=()):
    for key in TIMING + tuple(extra):
        positive(obj, path + [key])


def flag_list(flags, name):
    for f in flags:
        if f.startswith("--%s=" % name):
            return [v for v in f.split("=", 1)[1].split(",") if v]
    problems.append("settings.flags has no --%s" % name)
    return []


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "-"
    text = sys.stdin.read() if path == "-" else open(path).read()
    try:
        c = json.loads(text)
    except ValueError as e:
        print("check_compare_json: not JSON: %s" % e, file=sys.stderr)
        return 1
    for key in ("machine", "settings", "reference", "ours", "ratio", "ratio_of_fastest",
                "targets"):
        get(c, [key])
    for key in ("cpu", "kernel", "loadavg_start", "loadavg_end"):
        get(c, ["machine", key])
    for key in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        get(c, ["settings", "environment", key])
    if get(c, ["settings", "same_native_libraries"]) is not True:
        problems.append("the two sides mapped different native libraries")
    flags = get(c, ["settings", "flags"]) or []
    frames = ["T=" + t for t in flag_list(flags, "frames")]
    threads = ["threads=" + n for n in flag_list(flags, "threads")]

    for side, lib in (("reference", "torch"), ("ours", "libtorch")):
        for key in ("implementation", "what", "native_libraries"):
            get(c, [side, key])
        for key in ("version", "parallel_info", "config", "mkldnn_enabled", "num_interop_threads",
                    "flush_denormal"):
            get(c, [side, lib, key])
        if get(c, [side, "parameters"]) != EXPECTED_PARAMETERS:
            problems.append("%s.parameters differ from %s" % (side, EXPECTED_PARAMETERS))
        if not get(c, [side, "native_libraries"]):
            problems.append("%s.native_libraries is empty" % side)
        sections = ["retarget_ms", "retarget_network_ms"]
        for section in sections:
            get(c, [side, "what", section])
            for n in threads:
                for t in frames:
                    timing(c, [side, section, n, t])
        for key in ("batch", "T"):
            positive(c, [side, "batch_throughput", key])
        for n in threads:
            timing(c, [side, "batch_throughput", n], ("seq_per_s", "seq_per_s_best"))
        steps = ["train_step_ms"] + (["train_step_paper_losses_ms"] if side == "ours" else [])
        for section in steps:
            get(c, [side, "what", section])
            timing(c, [side, section], ("batch", "T", "threads"))

    for section in ("ratio", "ratio_of_fastest"):
        for kind in ("retarget", "retarget_vs_reference_network_only", "retarget_network"):
            for n in threads:
                for t in frames:
                    positive(c, [section, kind, n, t])
        for n in threads:
            positive(c, [section, "batch_throughput", n])
        positive(c, [section, "train_step"])
        positive(c, [section, "train_step_paper_losses"])

    targets = get(c, ["targets"]) or []
    if len(targets) != 3:
        problems.append("targets: expected 3 entries, got %d" % len(targets))
    for i, t in enumerate(targets):
        for key in ("name", "limit", "ratio", "met"):
            if key not in t:
                problems.append("targets[%d] has no %s" % (i, key))
        if t.get("ratio") is not None and t.get("met") != (t["ratio"] <= t.get("limit", 0)):
            problems.append("targets[%d].met disagrees with its ratio" % i)

    for p in problems:
        print("check_compare_json: " + p, file=sys.stderr)
    if not problems:
        print("check_compare_json: ok (%d thread counts x %d lengths)" % (len(threads), len(frames)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
