#!/usr/bin/env python3
# Merges the two halves of the side-by-side comparison (transmomo_reference.py's JSON and
# transmomo-bench-compare's JSON) into the one object scripts/bench/bench-compare.sh prints:
#   {"machine": ..., "settings": ..., "reference": ..., "ours": ..., "ratio": ...,
#    "ratio_of_fastest": ..., "targets": [...]}
# ratio = ours / reference time for times, ours / reference rate for throughput, from the
# medians; ratio_of_fastest the same from the fastest call of each side (less sensitive to a
# loaded machine). Standard library only.
#
# Usage: compare_report.py merge --reference R.json --ours O.json --settings S.json
#                                [--load-start "..."] [--busy FILE]
#        compare_report.py markdown COMPARE.json
import argparse
import json
import os
import platform
import sys

# The acceptance figures: (name, section, threads, T, limit).
TARGETS = [
    ("retarget T=64, batch 1, 1 thread", "retarget", "threads=1", "T=64", 0.6),
    ("retarget T=1024, batch 1, 1 thread", "retarget", "threads=1", "T=1024", 0.6),
    ("training step (BM_TrainStep), B=64, T=64, 2 threads", "train_step", None, None, 0.75),
]


def cpu_facts():
    facts = {"model": None, "logical_cpus": os.cpu_count(), "flags_of_interest": []}
    try:
        facts["usable_cpus"] = len(os.sched_getaffinity(0))
    except AttributeError:
        pass
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                key = key.strip()
                if key == "model name" and facts["model"] is None:
                    facts["model"] = value.strip()
                elif key == "flags" and not facts["flags_of_interest"]:
                    flags = set(value.split())
                    facts["flags_of_interest"] = sorted(
                        flags & {"avx", "avx2", "fma", "avx512f", "avx512_bf16", "avx512_vnni",
                                 "amx_tile"})
    except OSError:
        pass
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    facts["memory_gib"] = round(int(line.split()[1]) / 1024 / 1024, 1)
    except OSError:
        pass
    return facts


def loadavg():
    try:
        with open("/proc/loadavg") as f:
            return f.read().strip()
    except OSError:
        return None


def ratio(a, b):
    if a is None or b is None or b == 0:
        return None
    return a / b


def per_case(ours, ref, field, invert=False):
    """Ratios over {threads: {T: timing}} (or {threads: timing} for throughput)."""
    out = {}
    for threads, cases in ref.items():
        if not isinstance(cases, dict) or threads not in ours:
            continue
        if "median_ms" in cases:  # throughput: {threads: timing}
            a, b = ours[threads].get(field), cases.get(field)
            out[threads] = ratio(b, a) if invert else ratio(a, b)
            continue
        out[threads] = {}
        for t, timing in cases.items():
            mine = ours[threads].get(t, {})
            out[threads][t] = ratio(mine.get(field), timing.get(field))
    return out


def ratios(ours, ref, field):
    rate = "seq_per_s" if field == "median_ms" else "seq_per_s_best"
    throughput = per_case(ours["batch_throughput"], ref["batch_throughput"], rate)
    return {
        "retarget": per_case(ours["retarget_ms"], ref["retarget_ms"], field),
        "retarget_vs_reference_network_only":
            per_case(ours["retarget_ms"], ref["retarget_network_ms"], field),
        "retarget_network": per_case(ours["retarget_network_ms"], ref["retarget_network_ms"], field),
        "batch_throughput": {k: v for k, v in throughput.items()},
        "train_step": ratio(ours["train_step_ms"][field], ref["train_step_ms"][field]),
        "train_step_paper_losses":
            ratio(ours["train_step_paper_losses_ms"][field], ref["train_step_ms"][field]),
    }


def targets(r, r_fast):
    out = []
    for name, section, threads, t, limit in TARGETS:
        if section == "retarget":
            value = r["retarget"].get(threads, {}).get(t)
            fast = r_fast["retarget"].get(threads, {}).get(t)
            strict = r["retarget_vs_reference_network_only"].get(threads, {}).get(t)
        else:
            value, fast, strict = r["train_step"], r_fast["train_step"], None
        entry = {"name": name, "limit": limit, "ratio": value,
                 "met": None if value is None else value <= limit,
                 "ratio_of_fastest": fast}
        if section == "retarget":
            entry["ratio_vs_reference_network_only"] = strict
        if value is None:
            entry["note"] = "not measured in this run (see settings.frames)"
        out.append(entry)
    return out


def merge(args):
    with open(args.reference) as f:
        ref = json.load(f)
    with open(args.ours) as f:
        ours = json.load(f)
    with open(args.settings) as f:
        settings = json.load(f)
    machine = {"cpu": cpu_facts(), "kernel": platform.release(),
               "loadavg_start": args.load_start, "loadavg_end": loadavg()}
    if args.busy:
        with open(args.busy) as f:
            machine["busiest_processes_at_start"] = [l.rstrip() for l in f if l.strip()]
    same = sorted(ref.get("native_libraries", [])) == sorted(ours.get("native_libraries", []))
    settings["same_native_libraries"] = same
    r, r_fast = ratios(ours, ref, "median_ms"), ratios(ours, ref, "min_ms")
    result = {"machine": machine, "settings": settings, "reference": ref, "ours": ours,
              "ratio": r, "ratio_of_fastest": r_fast, "targets": targets(r, r_fast)}
    json.dump(result, sys.stdout, indent=2)
    sys.stdout.write("\n")


def fmt(v, digits=2):
    return "-" if v is None else ("%.*f" % (digits, v))


def markdown(args):
    with open(args.compare) as f:
        c = json.load(f)
    ref, ours, r = c["reference"], c["ours"], c["ratio"]
    rf = c["ratio_of_fastest"]
    lines = [
        "| case | reference (ms) | ours (ms) | ours / reference | ratio of fastest calls "
        "| reference, network only (ms) | ours, network only (ms) | ours / reference, "
        "network only | ours / ref. network only |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for threads, cases in ref["retarget_ms"].items():
        for t, timing in cases.items():
            mine = ours["retarget_ms"].get(threads, {}).get(t, {})
            net = ref["retarget_network_ms"].get(threads, {}).get(t, {})
            my_net = ours["retarget_network_ms"].get(threads, {}).get(t, {})
            lines.append("| retarget %s, batch 1, %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                t, threads.replace("=", " "), fmt(timing["median_ms"]), fmt(mine.get("median_ms")),
                fmt(r["retarget"][threads][t]), fmt(rf["retarget"][threads][t]),
                fmt(net.get("median_ms")), fmt(my_net.get("median_ms")),
                fmt(r["retarget_network"][threads][t]),
                fmt(r["retarget_vs_reference_network_only"][threads][t])))
    tp_ref, tp_ours = ref["batch_throughput"], ours["batch_throughput"]
    for threads, timing in tp_ref.items():
        if not isinstance(timing, dict):
            continue
        lines.append("| batch %d x T=%d, %s: sequences/s (ours / reference rate) | %s | %s | "
                     "%s | %s | | | | |" % (
                         tp_ref["batch"], tp_ref["T"], threads.replace("=", " "),
                         fmt(timing["seq_per_s"], 0), fmt(tp_ours[threads]["seq_per_s"], 0),
                         fmt(r["batch_throughput"][threads]), fmt(rf["batch_throughput"][threads])))
    ts = ref["train_step_ms"]
    for key, label, ratio_key in (
            ("train_step_ms", "BM_TrainStep (shipped recipe)", "train_step"),
            ("train_step_paper_losses_ms", "BM_TrainStepPaperLosses", "train_step_paper_losses")):
        lines.append("| training step B=%d, T=%d, %d threads: %s | %s | %s | %s | %s | | | | |" % (
            ts["batch"], ts["T"], ts["threads"], label, fmt(ts["median_ms"], 0),
            fmt(ours[key]["median_ms"], 0), fmt(r[ratio_key]), fmt(rf[ratio_key])))
    lines.append("")
    for t in c["targets"]:
        state = "not measured" if t["met"] is None else ("met" if t["met"] else "NOT met")
        lines.append("- %s: ours / reference %s (limit %.2f): %s" % (
            t["name"], fmt(t["ratio"]), t["limit"], state))
    lines.append("")
    lines.append("Machine: %s, %s logical CPUs; load average at start %s, at end %s." % (
        c["machine"]["cpu"].get("model"), c["machine"]["cpu"].get("logical_cpus"),
        c["machine"].get("loadavg_start"), c["machine"].get("loadavg_end")))
    print("\n".join(lines))


def main():
    p = argparse.ArgumentParser(description="Merge or tabulate the bench-compare JSON.")
    sub = p.add_subparsers(dest="command", required=True)
    m = sub.add_parser("merge")
    m.add_argument("--reference", required=True)
    m.add_argument("--ours", required=True)
    m.add_argument("--settings", required=True)
    m.add_argument("--load-start")
    m.add_argument("--busy")
    t = sub.add_parser("markdown")
    t.add_argument("compare")
    args = p.parse_args()
    merge(args) if args.command == "merge" else markdown(args)


if __name__ == "__main__":
    main()
