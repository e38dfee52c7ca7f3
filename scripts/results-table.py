#!/usr/bin/env python3
"""Prints the model card's main results table (markdown): transmomo-eval on the held-out
performers for the source-view, target-view and reference-still protocols and both character
sets, MSE of the service's default method (lifted 3D), the decoder, the lifted limbs, and the
rule baselines, with the default's ratio to the best rule.

Usage: scripts/results-table.py EVAL_BIN [--data MOCAP_DIR] [--pairs 2000]
                                [--truth target-body|source-performer] [--json-dir DIR]
(MOCAP_DIR default: $TRANSMOMO_DATA/mocap, TRANSMOMO_DATA defaulting to ../shared/data.)"""
import json
import os
import sys

from eval_runs import eval_command_line, flag, run_eval

PROTOCOLS = ["source-view", "target-view", "reference-still"]
CHARACTERS = ["default", "limb-groups"]
RULES = {"source-view": ["limb_norm"], "target-view": ["limb_norm"],
         "reference-still": ["limb_norm", "musepose_rule", "unianimate_rule"]}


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
    for p in PROTOCOLS:
        for c in CHARACTERS:
            j = run_eval(eval_bin, data, p, c, pairs, truth)
            if json_dir:
                with open(os.path.join(json_dir, f"{p}.{c}.json"), "w") as f:
                    json.dump(j, f, indent=2)
            m = j["methods"]
            cell = lambda k: f"{m[k]['mse']:.5f}" if k in m else "-"
            best = min(m[r]["mse"] for r in RULES[p])
            print(f"| {p} | {c} | **{cell('transmomo_lifted3d')}** | {cell('transmomo')} | "
                  f"{cell('transmomo_lifted')} | {cell('limb_norm')} | {cell('musepose_rule')} | "
                  f"{cell('unianimate_rule')} | {m['transmomo_lifted3d']['mse'] / best:.2f}x |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
