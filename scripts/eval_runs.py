"""Runs transmomo-eval on the held-out performers of the shipped model's mocap (the five folders
it was trained on) and returns its JSON; shared by scripts/accuracy-gate.py and
scripts/results-table.py."""
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FOLDERS = ["cmu_daz_przestr", "cmu_daz_salsa_beemsoft", "cmu_iclone_ccrig", "cmu_fairmotion",
           "bandai_namco_ds1"]


def default_mocap_dir():
    """$TRANSMOMO_DATA/mocap, TRANSMOMO_DATA defaulting to ../shared/data."""
    return os.path.join(
        os.environ.get("TRANSMOMO_DATA", os.path.join(ROOT, "..", "shared", "data")), "mocap")


def has_mocap(data):
    return os.path.isdir(os.path.join(data, FOLDERS[0]))


def run_eval(eval_bin, data, protocol, characters, pairs, truth="target-body"):
    """transmomo-eval's JSON for one protocol and character set."""
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([eval_bin, "--data", ",".join(os.path.join(data, f) for f in FOLDERS),
                        "--protocol", protocol, "--characters", characters, "--truth", truth,
                        "--max_pairs", str(pairs), "--threads", "2", "--json", out.name],
                       check=True, stdout=subprocess.DEVNULL)
        with open(out.name) as f:
            return json.load(f)
