#!/usr/bin/env python3
"""Prints the multi-person protocol's table (model/MODEL.md "Group dances") from the JSON of
`transmomo-eval --protocol multi-person --json FILE` runs, one row per file given.

Usage: scripts/eval/multi-person-table.py model/weights/eval/results/multi-person.*.json
"""
import json
import sys


def row(path):
    j = json.load(open(path))
    e, p = j["per_person"], j["placement"]
    name = f'{j["character_set"]}, {"detector noise" if j["input_noise"] != "none" else "clean"}'
    ratio = e["scene_unoccluded"]["mse"] / e["single_person_unoccluded"]["mse"]
    return (f'| {name} | {j["people"]} | {j["switches_per_1000_person_frames"]:.2f} | '
            f'{e["scene_unoccluded"]["mse"]:.6f} / {e["single_person_unoccluded"]["mse"]:.6f} '
            f'({ratio - 1:+.0%}) | {e["scene"]["mse"]:.6f} / {e["per_person"]["mse"]:.6f} / '
            f'{e["single_person"]["mse"]:.6f} | '
            f'{p["scene"]["distance_error"]:.4f} / {p["per_person"]["distance_error"]:.2f} | '
            f'{p["scene"]["size_ratio_log_error"]:.3f} / {p["per_person"]["size_ratio_log_error"]:.3f} | '
            f'{p["scene"]["depth_order_kept"]:.1%} / {p["per_person"]["depth_order_kept"]:.1%} |')


def main(paths):
    if not paths:
        sys.exit(__doc__)
    print("| characters, input | people | identity switches / 1,000 person-frames | "
          "MSE per person, nobody in front: scene / alone (change) | MSE per person, all: "
          "scene / the same track alone / alone | distance error: scene / per person | size-ratio log error: scene / "
          "per person | depth order kept: scene / per person |")
    print("|---|---|---|---|---|---|---|---|")
    for path in paths:
        print(row(path))


if __name__ == "__main__":
    main(sys.argv[1:])
