#!/usr/bin/env python3
"""Prints the model card's result tables (markdown) from transmomo-eval's JSON files.

Usage: scripts/eval/model-card-tables.py [EVAL_DIR]   (default model/weights/eval: source-view.json,
target-view.json, novel-view.json as written by the commands in model/MODEL.md).
       scripts/eval/model-card-tables.py --ablation DIR   (the ablation table from
<variant>-<steps>.<protocol>.json files written by scripts/training/eval-ablations.sh)."""
import json
import os
import sys

ablation = len(sys.argv) > 1 and sys.argv[1] == "--ablation"
args = sys.argv[2:] if ablation else sys.argv[1:]
d = args[0] if args else ("model/weights/eval/ablation" if ablation else "model/weights/eval")
NAMES = {
    "transmomo": "TransMoMo (ours), decoder",
    "transmomo_lifted": "TransMoMo (ours), lifted limbs: the source's 2D limbs x the decoded 3D length ratio",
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
    for key in ["transmomo", "transmomo_lifted", "limb_norm", "edn_global", "identity",
                "oracle_ln"]:
        if key in m:
            r = m[key]
            print(f"| {NAMES[key]} | {r['mse']:.5f} | {r['mae']:.4f} | "
                  f"{r['mse_same_motion']:.5f} | {r['mse_different_motion']:.5f} |")
    for key in ["transmomo", "transmomo_lifted"]:
        if key in m:
            t = m[key]["mse"]
            print(f"\n{NAMES[key].split(':')[0]}: / LN = {t / m['limb_norm']['mse']:.2f}, "
                  f"/ EDN = {t / m['edn_global']['mse']:.2f}")
    print()


if ablation:
    LABELS = {
        "paper": "the paper's losses (full)",
        "paper-no-cross": "w/o cross reconstruction",
        "paper-no-triplet": "w/o triplet",
        "paper-no-adv": "w/o adversarial",
        "shipped": "the paper's + cross-motion structure + cross-view (shipped recipe)",
    }
    rows = {}
    for f in sorted(os.listdir(d)):
        if not f.endswith(".json"):
            continue
        variant, protocol = f[:-5].rsplit(".", 1)
        rows.setdefault(variant, {})[protocol] = load(f)["methods"]
    print("| variant | steps | source-view MSE | / LN | / EDN | lifted limbs | target-view MSE | / LN | "
          "same / other motion (source-view) |")
    print("|---|---|---|---|---|---|---|---|---|")
    order = ["paper", "paper-no-cross", "paper-no-triplet", "paper-no-adv", "shipped"]
    for variant in sorted(rows, key=lambda v: (order.index(v.rsplit("-", 1)[0])
                                               if v.rsplit("-", 1)[0] in order else 99, v)):
        name, steps = variant.rsplit("-", 1)
        sv, tv = rows[variant].get("source-view"), rows[variant].get("target-view")
        cells = [LABELS.get(name, name), steps]
        if sv:
            t = sv["transmomo"]
            cells += [f"{t['mse']:.5f}", f"{t['mse'] / sv['limb_norm']['mse']:.2f}",
                      f"{t['mse'] / sv['edn_global']['mse']:.2f}",
                      f"{sv['transmomo_lifted']['mse']:.5f}" if "transmomo_lifted" in sv else ""]
        else:
            cells += ["", "", "", ""]
        if tv:
            t = tv["transmomo"]
            cells += [f"{t['mse']:.5f}", f"{t['mse'] / tv['limb_norm']['mse']:.2f}"]
        else:
            cells += ["", ""]
        cells.append(f"{sv['transmomo']['mse_same_motion']:.5f} / "
                     f"{sv['transmomo']['mse_different_motion']:.5f}" if sv else "")
        print("| " + " | ".join(cells) + " |")
    sys.exit(0)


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
