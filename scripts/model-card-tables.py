#!/usr/bin/env python3
"""Prints the model card's result tables (markdown) from transmomo-eval's JSON files.

Usage: scripts/model-card-tables.py [EVAL_DIR]   (default model/weights/eval: source-view.json,
target-view.json, novel-view.json as written by the commands in model/MODEL.md)."""
import json
import os
import sys

d = sys.argv[1] if len(sys.argv) > 1 else "model/weights/eval"
NAMES = {
    "transmomo": "TransMoMo (ours)",
    "limb_norm": "limb normalization (LN)",
    "edn_global": "EDN global normalization",
    "identity": "identity (copy the source)",
    "oracle_ln": "oracle-view LN: given the true yaw and 3D lengths (a ceiling, not a method)",
}


def load(name):
    with open(os.path.join(d, name)) as f:
        return json.load(f)


def table(j):
    m = j["methods"]
    print(f"{j['pairs']} pairs, {j['motions']} motions x {j['characters']} characters, "
          f"model `{j['model_version']}`\n")
    print("| method | MSE | MAE | MSE, target shows the same motion | MSE, another motion |")
    print("|---|---|---|---|---|")
    for key in ["transmomo", "limb_norm", "edn_global", "identity", "oracle_ln"]:
        if key in m:
            r = m[key]
            print(f"| {NAMES[key]} | {r['mse']:.5f} | {r['mae']:.4f} | "
                  f"{r['mse_same_motion']:.5f} | {r['mse_different_motion']:.5f} |")
    t = m["transmomo"]["mse"]
    print(f"\nTransMoMo / LN = {t / m['limb_norm']['mse']:.2f}, "
          f"TransMoMo / EDN = {t / m['edn_global']['mse']:.2f}\n")


for protocol in ["source-view", "target-view"]:
    print(f"### {protocol}\n")
    table(load(f"{protocol}.json"))

nv = load("novel-view.json")["methods"]
print("### novel-view\n")
print("| yaw offset (deg) | transmomo | oracle LN (ceiling) |")
print("|---|---|---|")
angles = sorted({int(k.split("@")[1]) for k in nv if "@" in k})
for a in angles:
    t = nv.get(f"transmomo@{a}", {}).get("mse")
    o = nv.get(f"oracle_ln@{a}", {}).get("mse")
    print(f"| {a} | {t:.5f} | {o:.6f} |" if o is not None else f"| {a} | {t:.5f} | |")
