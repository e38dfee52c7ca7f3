"""Runs transmomo-eval on the held-out performers of the shipped model's mocap (the five folders
it was trained on) and returns its JSON, and reads the command line the two callers share
(EVAL_BIN [--data MOCAP_DIR] ...); shared by scripts/eval/accuracy-gate.py and
scripts/eval/results-table.py."""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FOLDERS = ["cmu_daz_przestr", "cmu_daz_salsa_beemsoft", "cmu_iclone_ccrig", "cmu_fairmotion",
           "bandai_namco_ds1"]


def default_mocap_dir():
    """$TRANSMOMO_DATA/mocap, TRANSMOMO_DATA defaulting to ../shared/data."""
    return os.path.join(
        os.environ.get("TRANSMOMO_DATA", os.path.join(ROOT, "..", "shared", "data")), "mocap")


def flag(args, name, default):
    """The value after `name` in args, or `default` without it."""
    return args[args.index(name) + 1] if name in args else default


def eval_command_line(usage):
    """(EVAL_BIN, the mocap folder of --data or default_mocap_dir(), the arguments) of the
    command line; None after printing `usage` when there are no arguments."""
    args = sys.argv[1:]
    if not args:
        print(usage)
        return None
    return args[0], flag(args, "--data", default_mocap_dir()), args


def has_mocap(data):
    return os.path.isdir(os.path.join(data, FOLDERS[0]))


# The rules of each protocol as their users run them on clean input, and with the temporal
# filters they add to detector output (transmomo-eval's *_sg and *_euro rows).
RULES = {"source-view": ["limb_norm"], "target-view": ["limb_norm"],
         "reference-still": ["limb_norm", "musepose_rule", "unianimate_rule"]}
FILTERED_RULES = {"source-view": ["limb_norm_sg", "limb_norm_euro"],
                  "target-view": ["limb_norm_sg", "limb_norm_euro"],
                  "reference-still": ["limb_norm_sg", "limb_norm_euro", "musepose_rule_sg",
                                      "unianimate_rule_sg"]}


def run_eval(eval_bin, data, protocol, characters, pairs, truth="target-body", noise="none"):
    """transmomo-eval's JSON for one protocol and character set, on clean input or with
    `noise` ("detector": the seeded detector faults of --input_noise, strength 1); the
    cmu-subjects set on its validation bodies, read from DATA/../skeletons/cmu_subjects."""
    # The real bodies of --characters cmu-subjects sit beside the mocap folder.
    skeletons = os.path.join(data, "..", "skeletons", "cmu_subjects")
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([eval_bin, "--data", ",".join(os.path.join(data, f) for f in FOLDERS),
                        "--protocol", protocol, "--characters", characters, "--truth", truth,
                        "--max_pairs", str(pairs), "--threads", "2", "--input_noise", noise,
                        "--skeletons", skeletons, "--json", out.name],
                       check=True, stdout=subprocess.DEVNULL)
        with open(out.name) as f:
            return json.load(f)
