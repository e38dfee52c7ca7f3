#!/usr/bin/env python3
"""Prints the multi-person protocol's tables (model/MODEL.md "Group dances") from the JSON of
`transmomo-eval --protocol multi-person --json FILE` runs, one row per file given: the
accuracy per person, split by what the camera showed of each point, against the single-person
protocol on the same pairs and points; then identity and placement.

Usage: scripts/eval/multi-person-table.py model/weights/eval/results/multi-person.*.json
"""
import json
import sys


def name(j):
    return f'{j["character_set"]}, {"detector noise" if j["input_noise"] != "none" else "clean"}'


def versus(e, part):
    """'scene / alone (change)' of the per-person errors `part` ('' for every point)."""
    scene, alone = e["scene" + part]["mse"], e["single_person" + part]["mse"]
    return f"{scene:.6f} / {alone:.6f} ({scene / alone - 1:+.0%})"


def share(e, part):
    """The share of the scene's points in `part`."""
    total = sum(e["scene" + p]["points"] for p in ("_seen", "_hidden", "_undetected")
                if "scene" + p in e)
    return f'{e["scene" + part]["points"] / total:.1%}' if "scene" + part in e else "0%"


def accuracy_row(path):
    j = json.load(open(path))
    e = j["per_person"]
    cells = [name(j), str(j["people"]), versus(e, "_unoccluded"), versus(e, "_seen")]
    for part in ("_hidden", "_undetected"):
        cells.append(f"{share(e, part)}: {versus(e, part)}" if "scene" + part in e else "-")
    cells.append(versus(e, ""))
    return "| " + " | ".join(cells) + " |"


def placement_row(path):
    j = json.load(open(path))
    p = j["placement"]
    return (f'| {name(j)} | {j["switches_per_1000_person_frames"]:.2f} | '
            f'{p["scene"]["distance_error"]:.4f} / {p["per_person"]["distance_error"]:.2f} | '
            f'{p["scene"]["size_ratio_log_error"]:.3f} / '
            f'{p["per_person"]["size_ratio_log_error"]:.3f} | '
            f'{p["scene"]["depth_order_kept"]:.1%} / {p["per_person"]["depth_order_kept"]:.1%} |')


def main(paths):
    if not paths:
        sys.exit(__doc__)
    print("MSE per person, scene / the single-person protocol on the same pairs (and points)\n")
    print("| characters, input | people | people nobody stands in front of | every person, "
          "the points seen | points behind a nearer person (share): | frames the person is "
          "not detected in (share): | every point |")
    print("|---|---|---|---|---|---|---|")
    for path in paths:
        print(accuracy_row(path))
    print("\nIdentity and placement, scene / today's service once per person\n")
    print("| characters, input | identity switches / 1,000 person-frames | distance error | "
          "size-ratio log error | depth order kept |")
    print("|---|---|---|---|---|")
    for path in paths:
        print(placement_row(path))


if __name__ == "__main__":
    main(sys.argv[1:])
