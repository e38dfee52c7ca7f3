"""What the Python tests share (client/python/tests, client/comfyui/tests): the binaries and
data they use, a real transmomo-server started and stopped, and poses made here (examples/).

Environment: TRANSMOMO_SERVER (the server binary; default <repo>/build/bin/transmomo-server),
TRANSMOMO_CLI (the CLI; default <repo>/build/bin/transmomo), TRANSMOMO_ROOT (the repository;
default two folders above client/python), TRANSMOMO_MODEL (default the shipped weights),
TRANSMOMO_DATA (real detector output; default $TRANSMOMO_DEFAULT_DATA, else <repo>/../shared/data;
the tests that need it skip without it). A binary named by the environment must exist (the
test fails otherwise); without the environment a missing binary skips the tests that need it.
"""

import json
import math
import os
import shutil
import socket
import subprocess
import tempfile
import time
import unittest

import transmomo_client as tc

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("TRANSMOMO_ROOT") or os.path.normpath(os.path.join(HERE, "..", "..", ".."))
DATA = (os.environ.get("TRANSMOMO_DATA") or os.environ.get("TRANSMOMO_DEFAULT_DATA")
        or os.path.join(ROOT, "..", "shared", "data"))
TREADMILL = os.path.join(DATA, "keypoints2d", "deep_motion_editing_treadmill", "style_transfer",
                         "data", "treadmill", "json_inputs")

# COCO-18 point i = BODY_25 joint BODY25_OF_COCO18[i].
BODY25_OF_COCO18 = (0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)
R_WRIST, L_WRIST, R_HIP, L_HIP = 4, 7, 8, 11  # COCO-18
DANCE_CANVAS = (1280, 720)
STILL_CANVAS = (720, 960)


def binary(env, default):
    """(path, reason): the binary named by `env` (must exist) or `default` (may be absent)."""
    path = os.environ.get(env)
    if path:
        if not os.access(path, os.X_OK):
            raise AssertionError(f"{env}={path} is not an executable file")
        return path, None
    path = os.path.join(ROOT, default)
    if os.access(path, os.X_OK):
        return path, None
    return None, f"{path} is not built (or set {env})"


SERVER_BIN, SERVER_MISSING = binary("TRANSMOMO_SERVER", "build/bin/transmomo-server")
CLI_BIN, CLI_MISSING = binary("TRANSMOMO_CLI", "build/bin/transmomo")

def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]



class RunningServer:
    """A transmomo-server on a free local port (memory store, no auth) with the shipped model,
    its work folder and log under a temporary folder; ``address`` once started."""

    def __init__(self):
        if SERVER_BIN is None:
            raise unittest.SkipTest(SERVER_MISSING)
        self.work = tempfile.mkdtemp(prefix="transmomo-pytest-")
        self.process = None
        self.address = None
        model = os.environ.get("TRANSMOMO_MODEL") or os.path.join(
            ROOT, "model", "weights", "transmomo.safetensors")
        for attempt in range(3):
            address = f"127.0.0.1:{free_port()}"
            log_path = os.path.join(self.work, f"server{attempt}.log")
            with open(log_path, "w") as log:
                proc = subprocess.Popen(
                    [SERVER_BIN, "--listen", address, "--model", model, "--store", "memory",
                     "--insecure-no-auth", "--metrics_port", "0"],
                    cwd=self.work, stdout=log, stderr=subprocess.STDOUT)
            with tc.Client(address) as client:
                deadline = time.monotonic() + 60
                while proc.poll() is None and time.monotonic() < deadline:
                    if client.health(timeout=1.0):
                        self.process, self.address = proc, address
                        return
                    time.sleep(0.2)
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            with open(log_path) as fh:
                text = fh.read()
            if "address" not in text.lower() or attempt == 2:  # not a lost port race: give up
                raise RuntimeError(f"transmomo-server did not start SERVING on {address}:\n{text}")

    def stop(self):
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        shutil.rmtree(self.work, ignore_errors=True)


# ---- inputs made here --------------------------------------------------------------------------

def load_example(name):
    with open(os.path.join(ROOT, "examples", name)) as fh:
        return json.load(fh)


def hand(wrist, elbow, size):
    """21 points of a synthetic open hand at `wrist`, pointing away from `elbow`."""
    dx, dy = wrist[0] - elbow[0], wrist[1] - elbow[1]
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    points = [[wrist[0], wrist[1]]]
    for finger in range(5):
        a = (finger - 2) * 0.35
        fx, fy = ux * math.cos(a) - uy * math.sin(a), ux * math.sin(a) + uy * math.cos(a)
        for k in range(1, 5):
            r = size * (0.3 + 0.18 * k)
            points.append([wrist[0] + fx * r, wrist[1] + fy * r])
    return points


def face68(nose, size):
    return [[nose[0] + size * math.cos(2 * math.pi * k / 68),
             nose[1] + size * 0.8 * math.sin(2 * math.pi * k / 68)] for k in range(68)]


def flat(points_xy, scale=(1.0, 1.0)):
    out = []
    for x, y in points_xy:
        out += [x / scale[0], y / scale[1], 1.0]
    return out


def dance_frames(frames=48, no_right_hand=range(10, 20)):
    """POSE_KEYPOINT frames (DWPose-like, normalized to the 1280x720 canvas) of
    examples/dancer.json: its body as COCO-18, synthetic hands at the wrists (the right hand
    null in `no_right_hand`), a 68-point face at the nose."""
    clip = load_example("dancer.json")
    assert clip["layout"] == "body25"
    W, H = DANCE_CANVAS
    assert (clip["width"], clip["height"]) == (W, H)
    out = []
    for t, body in enumerate(clip["frames"][:frames]):
        def found(*joints):
            return all(body[j][2] >= 0.05 and body[j][:2] != [0, 0] for j in joints)
        pose = []
        for j in BODY25_OF_COCO18:
            x, y, c = body[j]
            pose += [x / W, y / H, 1.0] if c >= 0.05 and (x, y) != (0, 0) else [0, 0, 0]
        person = {"pose_keypoints_2d": pose,
                  "face_keypoints_2d": flat(face68(body[0], 14), (W, H)),
                  "hand_left_keypoints_2d": flat(hand(body[7], body[6], 40), (W, H))
                  if found(6, 7) else None,
                  "hand_right_keypoints_2d": None if t in no_right_hand or not found(3, 4)
                  else flat(hand(body[4], body[3], 40), (W, H))}
        out.append({"people": [person], "canvas_width": W, "canvas_height": H})
    return out


def still_frame():
    """One POSE_KEYPOINT frame in pixels of a 720x960 canvas: examples/walker.json's first
    frame (our 15 joints) as COCO-18, moved and scaled by 1.2, with hands."""
    clip = load_example("walker.json")
    ours = [[1.2 * x + 150, 1.2 * y + 60, c] for x, y, c in clip["frames"][0]]
    pose = []
    for j in BODY25_OF_COCO18:
        pose += [ours[j][0], ours[j][1], 1.0] if j < 15 else [0, 0, 0]
    W, H = STILL_CANVAS
    return {"people": [{"pose_keypoints_2d": pose, "face_keypoints_2d": None,
                        "hand_left_keypoints_2d": flat(hand(ours[7], ours[6], 30)),
                        "hand_right_keypoints_2d": flat(hand(ours[4], ours[3], 30))}],
            "canvas_width": W, "canvas_height": H}


