"""Tests of the Python client (client/python/transmomo_client) against a real transmomo-server.

Run: /usr/bin/python3 -m unittest discover -s client/python/tests -v (ctest: python_client).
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
import struct
import subprocess
import sys
import tempfile
import time
import unittest
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # client/python

import grpc  # noqa: E402

import transmomo_client as tc  # noqa: E402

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

_server = {}  # address, process, work folder, stubs folder


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def setUpModule():
    if SERVER_BIN is None:
        raise unittest.SkipTest(SERVER_MISSING)
    work = tempfile.mkdtemp(prefix="transmomo-pyclient-")
    _server["work"] = work
    # Stubs generated from the proto at test time, into the test's own folder.
    tc.load_stubs(os.path.join(work, "stubs"))
    model = os.environ.get("TRANSMOMO_MODEL") or os.path.join(
        ROOT, "model", "weights", "transmomo.safetensors")
    for attempt in range(3):
        address = f"127.0.0.1:{free_port()}"
        log = open(os.path.join(work, f"server{attempt}.log"), "w")
        proc = subprocess.Popen(
            [SERVER_BIN, "--listen", address, "--model", model, "--store", "memory",
             "--insecure-no-auth", "--metrics_port", "0"],
            cwd=work, stdout=log, stderr=subprocess.STDOUT)
        log.close()
        with tc.Client(address) as client:
            deadline = time.monotonic() + 60
            while proc.poll() is None and time.monotonic() < deadline:
                if client.health(timeout=1.0):
                    _server.update(address=address, process=proc)
                    return
                time.sleep(0.2)
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        with open(os.path.join(work, f"server{attempt}.log")) as fh:
            text = fh.read()
        if "address" not in text.lower() or attempt == 2:  # not a lost port race: give up
            raise RuntimeError(f"transmomo-server did not start SERVING on {address}:\n{text}")


def tearDownModule():
    proc = _server.get("process")
    if proc is not None and proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    if "work" in _server:
        shutil.rmtree(_server["work"], ignore_errors=True)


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


def triples(numbers):
    return [numbers[i:i + 3] for i in range(0, len(numbers), 3)]


def mid_hip(pose, scale=(1.0, 1.0)):
    p = triples(pose)
    assert p[R_HIP][2] == 1.0 and p[L_HIP][2] == 1.0, "a hip is missing"
    return ((p[R_HIP][0] + p[L_HIP][0]) / 2 * scale[0], (p[R_HIP][1] + p[L_HIP][1]) / 2 * scale[1])


def png_info(png):
    """(width, height, colour type, first row's first pixel, number of non-black pixels) of an
    8-bit PNG, decoded here (zlib and the five PNG filters)."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG signature"
    pos, idat, header = 8, b"", None
    while pos < len(png):
        length, kind = struct.unpack(">I4s", png[pos:pos + 8])
        body = png[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and interlace == 0
    channels = {0: 1, 2: 3, 6: 4}[colour]
    raw = zlib.decompress(idat)
    stride = width * channels
    prev = bytearray(stride)
    rows = []
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    lit = sum(1 for row in rows for x in range(width)
              if any(row[x * channels:(x + 1) * channels]))
    return width, height, colour, rows[0][:channels], lit, rows


class PoseKeypointOnStill(unittest.TestCase):
    """POSE_KEYPOINT dance (normalized, with hands) onto a POSE_KEYPOINT still (pixels)."""

    @classmethod
    def setUpClass(cls):
        cls.dance = dance_frames()
        cls.still = still_frame()
        cls.out = tc.retarget_onto_still(cls.dance, cls.still, server=_server["address"])

    def test_one_frame_per_dance_frame_on_the_still_canvas(self):
        self.assertEqual(len(self.out), len(self.dance))
        for f in self.out:
            self.assertEqual((f["canvas_width"], f["canvas_height"]), STILL_CANVAS)
            self.assertEqual(len(f["people"]), 1)
            self.assertEqual(len(f["people"][0]["pose_keypoints_2d"]), 54)

    def test_normalized_like_the_input_and_binary_confidence(self):
        for f in self.out:
            person = f["people"][0]
            for key in ("pose_keypoints_2d", "hand_left_keypoints_2d", "hand_right_keypoints_2d",
                        "face_keypoints_2d"):
                for x, y, c in triples(person[key] or []):
                    self.assertIn(c, (0, 1.0))
                    if c:  # normalized (a point may lie a little off the canvas)
                        self.assertTrue(abs(x) <= 1 and abs(y) <= 1, (key, x, y))
                    else:
                        self.assertEqual((x, y), (0, 0))

    def test_hands_and_face_where_the_source_had_them(self):
        for t, (f, src) in enumerate(zip(self.out, self.dance)):
            person = f["people"][0]
            for key in ("hand_left_keypoints_2d", "hand_right_keypoints_2d"):
                if src["people"][0][key] is None:
                    self.assertIsNone(person[key], (t, key))
                else:
                    self.assertEqual(len(person[key]), 63, (t, key))
                    self.assertTrue(all(c == 1.0 for _, _, c in triples(person[key])), (t, key))
            self.assertTrue(all(self.dance[t]["people"][0]["hand_right_keypoints_2d"] is None
                                for t in range(10, 20)))
            self.assertGreater(sum(1 for d in self.dance
                                   if d["people"][0]["hand_left_keypoints_2d"]), 40)
            face = person["face_keypoints_2d"]
            self.assertEqual(len(face), 210, t)  # 68 points padded with (0, 0, 0) pupils
            self.assertEqual(face[-6:], [0, 0, 0, 0, 0, 0])
            self.assertTrue(all(c == 1.0 for _, _, c in triples(face[:204])), t)

    def test_the_left_hand_sits_at_the_left_wrist(self):
        for f in self.out[:5]:
            person = f["people"][0]
            wrist = triples(person["pose_keypoints_2d"])[L_WRIST]
            hand0 = triples(person["hand_left_keypoints_2d"])[0]
            d = math.hypot((wrist[0] - hand0[0]) * STILL_CANVAS[0],
                           (wrist[1] - hand0[1]) * STILL_CANVAS[1])
            self.assertLess(d, 2.0)

    def test_first_mid_hip_at_the_stills(self):
        got = mid_hip(self.out[0]["people"][0]["pose_keypoints_2d"], STILL_CANVAS)
        want = mid_hip(self.still["people"][0]["pose_keypoints_2d"])
        self.assertLess(math.hypot(got[0] - want[0], got[1] - want[1]), 3.0, (got, want))

    def test_the_dance_moves(self):
        a = triples(self.out[0]["people"][0]["pose_keypoints_2d"])
        b = triples(self.out[30]["people"][0]["pose_keypoints_2d"])
        moved = max(math.hypot((p[0] - q[0]) * STILL_CANVAS[0], (p[1] - q[1]) * STILL_CANVAS[1])
                    for p, q in zip(a, b) if p[2] and q[2])
        self.assertGreater(moved, 5.0)

    def test_pixels_in_pixels_out_and_canvas_option(self):
        pixels = []
        for f in self.dance[:16]:
            p = dict(f["people"][0])
            for key in ("pose_keypoints_2d", "hand_left_keypoints_2d", "face_keypoints_2d"):
                p[key] = [v * DANCE_CANVAS[i % 3] if i % 3 < 2 else v
                          for i, v in enumerate(p[key])]
            p["hand_right_keypoints_2d"] = None
            pixels.append(dict(f, people=[p]))
        out = tc.retarget_onto_still(pixels, self.still, server=_server["address"])
        self.assertEqual(len(out), 16)
        self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]), STILL_CANVAS)
        self.assertIsNone(out[0]["people"][0]["hand_right_keypoints_2d"])
        hip = mid_hip(out[0]["people"][0]["pose_keypoints_2d"])
        want = mid_hip(self.still["people"][0]["pose_keypoints_2d"])
        self.assertLess(math.hypot(hip[0] - want[0], hip[1] - want[1]), 3.0)
        # Same poses normalized by the first call: pixels / canvas.
        self.assertAlmostEqual(hip[0] / STILL_CANVAS[0],
                               mid_hip(self.out[0]["people"][0]["pose_keypoints_2d"])[0], 3)
        # width x height: the canvas and the poses scaled to it.
        half = tc.retarget_onto_still(pixels, self.still, server=_server["address"],
                                      width=360, height=480)
        self.assertEqual((half[0]["canvas_width"], half[0]["canvas_height"]), (360, 480))
        hip2 = mid_hip(half[0]["people"][0]["pose_keypoints_2d"])
        self.assertAlmostEqual(hip2[0], hip[0] / 2, 1)
        self.assertAlmostEqual(hip2[1], hip[1] / 2, 1)

    def test_a_client_and_our_json_still(self):
        walker = load_example("walker.json")
        walker["frames"] = walker["frames"][:1]
        with tc.Client(_server["address"]) as client:
            out = client.retarget_onto_still(self.dance[:8], walker, method="decoder")
            # The cleaning as named: the server says what ran.
            req, _ = client.retarget_request(self.dance[:8], walker, smoothing="off")
            self.assertEqual(client.retarget(req).source_cleaning.smoothing, 2)  # SMOOTHING_OFF
            req, _ = client.retarget_request(self.dance[:8], walker)
            self.assertEqual(client.retarget(req).source_cleaning.smoothing, 1)  # ROBUST
        self.assertEqual(len(out), 8)
        self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]),
                         (walker["width"], walker["height"]))


class PngOnStill(unittest.TestCase):
    def test_png_frames(self):
        dance = dance_frames(frames=12)
        pngs = tc.retarget_onto_still(dance, still_frame(), server=_server["address"],
                                      output="png")
        self.assertEqual(len(pngs), 12)
        for png in pngs:
            self.assertIsInstance(png, bytes)
            self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
            self.assertEqual(struct.unpack(">II", png[16:24]), STILL_CANVAS)  # IHDR
        width, height, colour, corner, lit, rows = png_info(pngs[0])
        self.assertEqual((width, height, colour), (*STILL_CANVAS, 2))
        self.assertEqual(corner, b"\x00\x00\x00")  # a black canvas
        self.assertGreater(lit, 500)  # the skeleton
        # The hands' points are drawn pure blue (controlnet_aux's hand joints).
        blue = sum(row.count(b"\x00\x00\xff") for row in rows)
        self.assertGreater(blue, 20)

    def test_png_size_option(self):
        pngs = tc.retarget_onto_still(dance_frames(frames=8), still_frame(),
                                      server=_server["address"], output="png", width=256,
                                      height=320)
        self.assertEqual(len(pngs), 8)
        self.assertEqual(struct.unpack(">II", pngs[0][16:24]), (256, 320))


class Errors(unittest.TestCase):
    def assertValueError(self, *words, **call):
        dance = call.pop("dance", dance_frames(frames=8))
        still = call.pop("still", still_frame())
        with self.assertRaises(ValueError) as e:
            tc.retarget_onto_still(dance, still, server=_server["address"], **call)
        for w in words:
            self.assertIn(w, str(e.exception))
        return str(e.exception)

    def test_bad_inputs_name_what_is_wrong(self):
        bad = dance_frames(frames=8)
        bad[3]["people"][0]["pose_keypoints_2d"] = bad[3]["people"][0]["pose_keypoints_2d"][:51]
        self.assertValueError("dance", "frame 3", "pose_keypoints_2d", "51", dance=bad)
        still = still_frame()
        del still["canvas_width"]
        self.assertValueError("still", "canvas_width", still=still)
        hand_bad = still_frame()
        hand_bad["people"][0]["hand_left_keypoints_2d"] = [1, 2, 3]
        self.assertValueError("still", "hand_left_keypoints_2d", "3 numbers", still=hand_bad)
        self.assertValueError("dance", "empty list", dance=[])
        self.assertValueError("dance", "no person", dance=[{"people": [], "canvas_width": 64,
                                                            "canvas_height": 64}])
        self.assertValueError("dance", "no such file", dance="/nonexistent/dance.json")
        self.assertValueError("dance", "int", dance=42)
        self.assertValueError("still", "neither", still={"foo": 1})
        ours = load_example("walker.json")
        ours["layout"] = "body99"
        self.assertValueError("still", "unknown layout", "body99", still=ours)
        ours = load_example("walker.json")
        ours["frames"][2] = ours["frames"][2][:14]
        self.assertValueError("dance", "frame 2", "14 points", dance=ours)
        self.assertValueError("output", "jpeg", output="jpeg")
        self.assertValueError("method", "fastest", method="fastest")
        self.assertValueError("smoothing", "strong", smoothing="strong")
        self.assertValueError("width", width=0)

    def test_server_errors_carry_the_grpc_code(self):
        dance = dance_frames(frames=8)
        for f in dance:  # no right wrist in any frame: the server refuses the source
            f["people"][0]["pose_keypoints_2d"][3 * R_WRIST:3 * R_WRIST + 3] = [0, 0, 0]
        with self.assertRaises(tc.TransmomoError) as e:
            tc.retarget_onto_still(dance, still_frame(), server=_server["address"])
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("RWrist", e.exception.details)
        self.assertIn("INVALID_ARGUMENT", str(e.exception))
        with self.assertRaises(tc.TransmomoError) as e:
            tc.retarget_onto_still(dance_frames(frames=8), actor_id="nobody",
                                   server=_server["address"])
        self.assertEqual(e.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertIn("nobody", e.exception.details)
        with self.assertRaises(tc.TransmomoError) as e:  # a view the method cannot give
            tc.retarget_onto_still(dance_frames(frames=8), still_frame(),
                                   server=_server["address"], method="lifted", view="target",
                                   output="png")
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(e.exception.rpc, "RenderView")
        with self.assertRaises(tc.TransmomoError) as e:  # nobody listens there
            tc.retarget_onto_still(dance_frames(frames=8), still_frame(),
                                   server=f"127.0.0.1:{free_port()}", timeout=10)
        self.assertEqual(e.exception.code, grpc.StatusCode.UNAVAILABLE)

    def test_actor_target(self):
        with tc.Client(_server["address"]) as client:
            client.create_actor("still-actor", still_frame(), overwrite=True)
            out = client.retarget_onto_still(dance_frames(frames=8), actor_id="still-actor")
        self.assertEqual(len(out), 8)
        self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]), STILL_CANVAS)


class ReadingInputs(unittest.TestCase):
    """The readers alone (no server)."""

    def test_openpose_node_quirks_and_tracking(self):
        W, H = 512, 512
        body = [v for j in range(18) for v in (0.3 + 0.01 * j, 0.2 + 0.03 * j, 1.0)]
        quirk = [-1 / W, -1 / H, 1.0] * 21
        small = {"pose_keypoints_2d": [0.1, 0.1, 1.0] * 2 + [0, 0, 0] * 16}
        frame = {"people": [small, {"pose_keypoints_2d": body, "hand_left_keypoints_2d": quirk,
                                    "face_keypoints_2d": [0.5, 0.5, 1.0] * 70}],
                 "canvas_width": W, "canvas_height": H}
        clip = tc.load_clip([frame, frame])
        self.assertTrue(clip.normalized_input)
        self.assertEqual(clip.layout, "coco18")
        self.assertEqual(clip.frames[0][0], [0.3 * W, 0.2 * H, 1.0])  # the bigger person
        self.assertEqual(clip.hand_left[0], [[0.0, 0.0, 0.0]] * 21)  # (-1/W, -1/H, 1): missing
        self.assertEqual(len(clip.face[1]), 70)
        self.assertIsNone(clip.hand_right)

    def test_path_inputs(self):
        with tempfile.TemporaryDirectory() as tmp:
            pk = os.path.join(tmp, "dance.json")
            with open(pk, "w") as fh:
                json.dump(dance_frames(frames=4), fh)
            clip = tc.load_clip(pk)
            self.assertEqual((len(clip), clip.width, clip.height), (4, *DANCE_CANVAS))
            self.assertEqual(len(clip.hand_right[0]), 21)
            self.assertEqual(len(clip.face[0]), 68)  # as given (DWPose nodes give 70)
            clip = tc.load_clip(os.path.join(ROOT, "examples", "dancer.json"))
            self.assertEqual((clip.layout, len(clip)), ("body25", 120))
            broken = os.path.join(tmp, "broken.json")
            with open(broken, "w") as fh:
                fh.write("[{")
            with self.assertRaises(ValueError) as e:
                tc.load_clip(broken, origin="dance")
            self.assertIn("broken.json", str(e.exception))

    def test_output_conversion(self):
        pb2, _ = tc.load_stubs()
        seq = pb2.KeypointSequence(layout=1, frames=1, joints=15, width=100, height=50, fps=30)
        seq.data.extend([10.0, 20.0, 1.0] * 14 + [0.0, 0.0, 0.0])
        (frame,) = tc.pose_keypoint_frames(seq, normalized=True)
        pose = frame["people"][0]["pose_keypoints_2d"]
        self.assertEqual(pose[:3], [0.1, 0.4, 1.0])
        self.assertEqual(pose[3 * 13:3 * 14], [0, 0, 0])  # LAnkle (ours 14) missing
        self.assertEqual(pose[3 * 14:], [0] * 12)  # no eyes or ears in our 15 joints
        self.assertIsNone(frame["people"][0]["hand_left_keypoints_2d"])
        seq.data[:] = [0.0] * 45
        (frame,) = tc.pose_keypoint_frames(seq, normalized=False)
        self.assertEqual(frame["people"], [])


class ThroughTheCli(unittest.TestCase):
    """Inputs in other formats, converted with the transmomo CLI."""

    def setUp(self):
        if CLI_BIN is None:
            self.skipTest(CLI_MISSING)

    def test_openpose_folder_dance(self):
        # examples/dancer.json (BODY_25) written as an OpenPose output folder, one file a frame.
        clip = load_example("dancer.json")
        with tempfile.TemporaryDirectory() as tmp:
            folder = os.path.join(tmp, "openpose")
            os.mkdir(folder)
            for t, body in enumerate(clip["frames"][:24]):
                with open(os.path.join(folder, f"dance_{t:012d}_keypoints.json"), "w") as fh:
                    json.dump({"version": 1.3, "people": [
                        {"pose_keypoints_2d": [v for p in body for v in p]}]}, fh)
            with self.assertRaises(ValueError) as e:  # no CLI to read it with
                tc.retarget_onto_still(folder, still_frame(), server=_server["address"],
                                       cli=os.path.join(tmp, "no-such-cli"))
            self.assertIn("dance", str(e.exception))
            out = tc.retarget_onto_still(folder, still_frame(), server=_server["address"],
                                         cli=CLI_BIN)
            self.assertEqual(len(out), 24)
            self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]), STILL_CANVAS)
            x, y, c = out[0]["people"][0]["pose_keypoints_2d"][:3]
            self.assertEqual(c, 1.0)
            self.assertGreater(max(x, y), 1.0)  # pixels in, pixels out
            # A file the CLI refuses: ValueError carrying its message.
            bad = os.path.join(tmp, "bad.json")
            with open(bad, "w") as fh:
                json.dump({"people": [{"pose_keypoints_2d": [1, 2, 3]}]}, fh)
            with self.assertRaises(ValueError) as e:
                tc.retarget_onto_still(bad, still_frame(), server=_server["address"],
                                       cli=CLI_BIN)
            self.assertIn("bad.json", str(e.exception))
            self.assertIn("convert failed", str(e.exception))

    def test_treadmill_openpose_frame_as_still(self):
        if not os.path.isdir(TREADMILL):
            self.skipTest(f"no real data at {TREADMILL} (set TRANSMOMO_DATA)")
        clips = sorted(os.listdir(TREADMILL))
        still_path = os.path.join(TREADMILL, clips[0], sorted(os.listdir(
            os.path.join(TREADMILL, clips[0])))[0])
        still = tc.load_clip(still_path, cli=CLI_BIN)
        self.assertEqual(len(still), 1)
        dance = os.path.join(ROOT, "examples", "dancer.json")  # our format, read natively
        with tc.Client(_server["address"], cli=CLI_BIN) as client:
            out = client.retarget_onto_still(dance, still_path)
            pngs = client.retarget_onto_still(dance, still_path, output="png")
        self.assertEqual(len(out), 120)
        self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]),
                         (still.width, still.height))
        body = triples(out[0]["people"][0]["pose_keypoints_2d"])
        self.assertTrue(all(c == 1.0 for _, _, c in body[:14]))
        self.assertEqual(len(pngs), 120)
        self.assertEqual(struct.unpack(">II", pngs[0][16:24]), (still.width, still.height))

    def test_treadmill_openpose_folder_dance(self):
        if not os.path.isdir(TREADMILL):
            self.skipTest(f"no real data at {TREADMILL} (set TRANSMOMO_DATA)")
        clips = sorted(os.listdir(TREADMILL))
        folder = os.path.join(TREADMILL, clips[0])  # BODY_25 + hands, one file a frame
        dance = tc.load_clip(folder, cli=CLI_BIN)
        frames = tc.retarget_onto_still(folder, still_frame(), server=_server["address"],
                                        cli=CLI_BIN)
        self.assertEqual(len(frames), len(dance))
        self.assertEqual((frames[0]["canvas_width"], frames[0]["canvas_height"]), STILL_CANVAS)
        with_hands = sum(1 for f in frames if f["people"] and
                         f["people"][0]["hand_left_keypoints_2d"] is not None)
        if dance.hand_left is None:  # a CLI that does not read hands yet
            self.assertEqual(with_hands, 0)
        else:
            self.assertGreater(with_hands, len(frames) // 2)


if __name__ == "__main__":
    unittest.main()
