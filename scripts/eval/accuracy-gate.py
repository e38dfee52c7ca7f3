#!/usr/bin/env python3
"""The accuracy gate: runs transmomo-eval with the shipped weights on a few pairs of the real
mocap, for every protocol and the three character sets (cmu-subjects on its validation bodies), and compares each method's MSE ratio to its
rule baseline with the committed values (model/weights/eval/accuracy-gate.json, also printed in
model/MODEL.md). Fails when a ratio rises above its committed value by more than 5 %.

Usage: scripts/eval/accuracy-gate.py EVAL_BIN [--data DIR] [--write]
  --data DIR   the mocap folder (default $TRANSMOMO_DATA/mocap, TRANSMOMO_DATA defaulting to
               ../shared/data); without it the gate skips (exit 77) unless
               TRANSMOMO_REQUIRE_DATA=1 (CI), where it fails.
  --write      measure and write the committed values instead of checking them.
The ratios: transmomo_lifted3d (the service's default) and transmomo (the decoder) over LN in
the source-view, target-view and novel-view protocols; over the best still rule (LN from the
still, MusePose's, UniAnimate's) in the reference-still protocol. With detector noise on the
inputs (--input_noise detector; keys ".../detector"), for the source-view, target-view and
reference-still protocols: the same methods over the best filtered rule (each rule on inputs
filtered by Savitzky-Golay or One-Euro), and the default's jitter (acceleration error) over the
filtered rules' lowest ("transmomo_lifted3d_jitter")."""
import json
import os
import sys

from eval_runs import FILTERED_RULES, ROOT, eval_command_line, has_mocap, run_eval

GATE = os.path.join(ROOT, "model", "weights", "eval", "accuracy-gate.json")
PROTOCOLS = ["source-view", "target-view", "reference-still", "novel-view"]
NOISY_PROTOCOLS = ["source-view", "target-view", "reference-still"]
CHARACTERS = ["default", "limb-groups", "cmu-subjects"]
PAIRS = 200
TOLERANCE = 1.05
STILL_RULES = ["limb_norm", "musepose_rule", "unianimate_rule"]


def noisy_ratios(eval_bin, data, protocol, characters):
    m = run_eval(eval_bin, data, protocol, characters, PAIRS, noise="detector")["methods"]
    base = min(m[r]["mse"] for r in FILTERED_RULES[protocol])
    jitter = min(m[r]["accel_error"] for r in FILTERED_RULES[protocol])
    out = {k: m[k]["mse"] / base for k in ["transmomo_lifted3d", "transmomo"]}
    out["transmomo_lifted3d_jitter"] = m["transmomo_lifted3d"]["accel_error"] / jitter
    return out


def ratios(eval_bin, data, protocol, characters):
    m = run_eval(eval_bin, data, protocol, characters, PAIRS)["methods"]
    if protocol == "reference-still":
        base = min(m[r]["mse"] for r in STILL_RULES)
    elif protocol == "novel-view":  # every offset has as many frames: the mean is the MSE
        offsets = [k for k in m if k.startswith("limb_norm@")]
        base = sum(m[k]["mse"] for k in offsets) / len(offsets)
    else:
        base = m["limb_norm"]["mse"]
    return {k: m[k]["mse"] / base for k in ["transmomo_lifted3d", "transmomo"]}


def main():
    command_line = eval_command_line(__doc__)
    if command_line is None:
        return 2
    eval_bin, data, args = command_line
    write = "--write" in args
    if not has_mocap(data):
        msg = f"accuracy gate: no mocap at {data}"
        if os.environ.get("TRANSMOMO_REQUIRE_DATA") == "1":
            print(msg + " and TRANSMOMO_REQUIRE_DATA=1: failing")
            return 1
        print(msg + ": skipped")
        return 77
    measured = {f"{p}/{c}": ratios(eval_bin, data, p, c) for p in PROTOCOLS for c in CHARACTERS}
    measured.update({f"{p}/{c}/detector": noisy_ratios(eval_bin, data, p, c)
                     for p in NOISY_PROTOCOLS for c in CHARACTERS})
    if write:
        with open(GATE, "w") as f:
            json.dump({"pairs": PAIRS, "tolerance": TOLERANCE, "ratios": measured}, f, indent=2)
            f.write("\n")
        print(f"wrote {GATE}")
    committed = json.load(open(GATE))["ratios"]
    failed = 0
    print("| protocol / characters | method | ratio | committed | limit |")
    print("|---|---|---|---|---|")
    for key, got in measured.items():
        for method, ratio in got.items():
            want = committed[key][method]
            bad = ratio > want * TOLERANCE
            failed += bad
            print(f"| {key} | {method} | {ratio:.3f} | {want:.3f} | {want * TOLERANCE:.3f}"
                  f"{' FAILED' if bad else ''} |")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
