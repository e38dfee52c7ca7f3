#!/usr/bin/env python3
"""Prints the model card's main results tables (markdown): transmomo-eval on the held-out
performers for the source-view, target-view and reference-still protocols and both character
sets, on clean input and with detector noise on every input (--input_noise detector), MSE of
the service's default method (lifted 3D), the decoder, the lifted limbs and the rule baselines,
with the default's ratio to the best rule; with noise also the rules with the temporal filters
their users add (Savitzky-Golay, One-Euro), the jitter (acceleration error) and the limb-length
variation (the mean coefficient of variation of the 2D limb lengths over time; the truth's own
varies with foreshortening); then how well each method knows the target's body (the
per-limb-group 3D length estimates of the targets against the truth, transmomo-eval's
length_errors) in the source-view (a clip target) and reference-still (one still) protocols.

Usage: scripts/eval/results-table.py EVAL_BIN [--data MOCAP_DIR] [--pairs 2000]
                                [--truth target-body|source-performer] [--json-dir DIR]
(MOCAP_DIR default: $TRANSMOMO_DATA/mocap, TRANSMOMO_DATA defaulting to ../shared/data.)"""
import json
import os
import sys

from eval_runs import FILTERED_RULES, RULES, eval_command_line, flag, run_eval

PROTOCOLS = ["source-view", "target-view", "reference-still"]
CHARACTERS = ["default", "limb-groups", "cmu-subjects"]
LENGTH_ESTIMATES = [("transmomo_floored", "default, source's view"),
                    ("transmomo_fused", "default, turned views"),
                    ("transmomo_decoded", "decoder"), ("limb_norm", "LN (2D maximum)")]
GROUPS = ["neck", "shoulders", "arms", "forearms", "spine", "pelvis", "thighs", "shins"]
NAMES = {"limb_norm_sg": "LN + SG", "limb_norm_euro": "LN + One-Euro",
         "musepose_rule_sg": "MusePose + SG", "unianimate_rule_sg": "UniAnimate + SG"}


def print_length_errors(lengths):
    """The error (%) of each length estimate of the targets, per limb group."""
    print("\nThe targets' bodies as each method estimates them: the error of the "
          "per-limb-group 3D lengths against the truth, %, in the clip's units, and of the "
          "proportions (the common scale removed); the mean over the targets of the pairs\n")
    print("| protocol | characters | estimate | mean | " + " | ".join(GROUPS) +
          " | proportions |")
    print("|---|---|---|---|" + "---|" * len(GROUPS) + "---|")
    for p in ["source-view", "reference-still"]:
        for c in CHARACTERS:
            for key, name in LENGTH_ESTIMATES:
                e = lengths.get((p, c), {}).get(key)
                if e is None:
                    continue
                groups = " | ".join(f"{100 * g:.1f}" for g in e["groups"])
                print(f"| {p} | {c} | {name} | {100 * e['mean']:.1f} | {groups} | "
                      f"{100 * e['proportions_mean']:.1f} |")


def main():
    command_line = eval_command_line(__doc__)
    if command_line is None:
        return 2
    eval_bin, data, args = command_line
    pairs = flag(args, "--pairs", "2000")
    truth = flag(args, "--truth", "target-body")
    json_dir = flag(args, "--json-dir", None)
    print(f"{pairs} pairs per row, truth `{truth}`; MSE in target body heights squared\n")
    print("| protocol | characters | **lifted 3D (default)** | decoder | lifted limbs | LN | "
          "MusePose rule | UniAnimate rule | default / best rule |")
    print("|---|---|---|---|---|---|---|---|---|")
    lengths = {}
    for p in PROTOCOLS:
        for c in CHARACTERS:
            j = run_eval(eval_bin, data, p, c, pairs, truth)
            if json_dir:
                with open(os.path.join(json_dir, f"{p}.{c}.json"), "w") as f:
                    json.dump(j, f, indent=2)
            lengths[(p, c)] = j.get("length_errors", {})
            m = j["methods"]
            cell = lambda k: f"{m[k]['mse']:.5f}" if k in m else "-"
            best = min(m[r]["mse"] for r in RULES[p])
            print(f"| {p} | {c} | **{cell('transmomo_lifted3d')}** | {cell('transmomo')} | "
                  f"{cell('transmomo_lifted')} | {cell('limb_norm')} | {cell('musepose_rule')} | "
                  f"{cell('unianimate_rule')} | {m['transmomo_lifted3d']['mse'] / best:.2f}x |")
    print_length_errors(lengths)
    print(f"\nWith detector noise on every input (`--input_noise detector`, strength 1; the truth "
          f"clean): MSE, and jitter = acceleration error in body heights per frame squared\n")
    print("| protocol | characters | **lifted 3D (default)** | decoder | LN | best filtered rule | "
          "default / best filtered | jitter: default | jitter: filtered rules' lowest | "
          "jitter ratio | limb CV: default / best filtered / truth |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for p in PROTOCOLS:
        for c in CHARACTERS:
            j = run_eval(eval_bin, data, p, c, pairs, truth, noise="detector")
            if json_dir:
                with open(os.path.join(json_dir, f"{p}.{c}.detector.json"), "w") as f:
                    json.dump(j, f, indent=2)
            m = j["methods"]
            d = m["transmomo_lifted3d"]
            best = min(FILTERED_RULES[p], key=lambda r: m[r]["mse"])
            calm = min(m[r]["accel_error"] for r in FILTERED_RULES[p])
            print(f"| {p} | {c} | **{d['mse']:.5f}** | {m['transmomo']['mse']:.5f} | "
                  f"{m['limb_norm']['mse']:.5f} | {NAMES[best]} {m[best]['mse']:.5f} | "
                  f"{d['mse'] / m[best]['mse']:.2f}x | {d['accel_error']:.5f} | {calm:.5f} | "
                  f"{d['accel_error'] / calm:.2f}x | {d['limb_cv']:.3f} / {m[best]['limb_cv']:.3f} / "
                  f"{j['truth_limb_cv']:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
