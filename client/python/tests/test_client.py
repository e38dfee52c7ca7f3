"""Tests of the installed Python client (the transmomo-client wheel of client/python) against a
real transmomo-server.

Run: scripts/ci/python-wheel-test.sh (ctest: python_client), which builds the wheel offline,
installs it into a clean folder and runs these tests from another directory with that folder on
PYTHONPATH; the tests import the installed package, never the source folder. The environment
they read: fixtures.py.
"""

import json
import math
import os
import struct
import tempfile
import unittest
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))

import grpc  # noqa: E402

import transmomo_client as tc  # noqa: E402

from fixtures import (DANCE_CANVAS, L_HIP, L_WRIST, R_HIP, R_WRIST, ROOT,  # noqa: E402
                      STILL_CANVAS, TREADMILL, RunningServer, dance_frames, free_port, hand,
                      load_example, still_frame)

_server = {}  # address


def setUpModule():
    _server["running"] = RunningServer()
    _server["address"] = _server["running"].address


def tearDownModule():
    if "running" in _server:
        _server["running"].stop()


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


class Installed(unittest.TestCase):
    """The package as installed from the wheel: its stubs were generated when it was built."""

    def test_imported_from_the_install_not_the_source(self):
        source = os.path.normpath(os.path.join(HERE, ".."))
        pb2, pb2_grpc = tc.load_stubs()
        for module in (tc, pb2, pb2_grpc):
            self.assertFalse(os.path.abspath(module.__file__).startswith(source + os.sep),
                             f"{module.__name__} imported from the source tree: {module.__file__}")
        install = os.path.dirname(os.path.dirname(os.path.abspath(tc.__file__)))
        self.assertTrue(os.path.abspath(pb2.__file__).startswith(install + os.sep),
                        f"the stubs are not the package's: {pb2.__file__}")
        self.assertFalse(hasattr(tc, "generate_stubs"))

    def test_raw_rpcs(self):
        pb2, _ = tc.load_stubs()
        with tc.Client(_server["address"]) as client:
            client.create_actor("raw-rpcs", still_frame(), overwrite=True)
            self.assertEqual(client.get_actor("raw-rpcs").profile.actor_id, "raw-rpcs")
            self.assertIn("raw-rpcs", [a.actor_id for a in client.list_actors(page_size=1)])
            codes = client.encode(pb2.EncodeRequest(
                sequence_file=client.file(still_frame(), "still"))).codes
            decoded = client.decode(pb2.DecodeRequest(codes=codes))
            self.assertEqual(decoded.joints2d.frames, 1)
            client.delete_actor("raw-rpcs")
            with self.assertRaises(tc.TransmomoError) as e:
                client.get_actor("raw-rpcs")
            self.assertEqual(e.exception.code, grpc.StatusCode.NOT_FOUND)

    def test_tls_options_are_checked_before_any_call(self):
        with self.assertRaises(ValueError) as e:
            tc.Client(_server["address"], tls_cert="client.pem")
        self.assertIn("tls_cert and tls_key go together", str(e.exception))
        with self.assertRaises(ValueError) as e:
            tc.Client(_server["address"], tls_server_name="localhost")
        self.assertIn("tls_server_name needs TLS", str(e.exception))
        with self.assertRaises(ValueError) as e:
            tc.Client(_server["address"], tls_ca="/nonexistent/ca.pem")
        self.assertIn("tls_ca /nonexistent/ca.pem: cannot read", str(e.exception))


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
            req = client.retarget_request(self.dance[:8], walker, smoothing="off")
            self.assertEqual(client.retarget(req).source_cleaning.smoothing, 2)  # SMOOTHING_OFF
            req = client.retarget_request(self.dance[:8], walker)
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
    def assertRefused(self, error, *words, **call):
        dance = call.pop("dance", dance_frames(frames=8))
        still = call.pop("still", still_frame())
        with self.assertRaises(error) as e:
            tc.retarget_onto_still(dance, still, server=_server["address"], **call)
        for w in words:
            self.assertIn(w, str(e.exception))
        if error is tc.TransmomoError:
            self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        return str(e.exception)

    def test_bad_inputs_name_what_is_wrong(self):
        # What is wrong inside a file: the server's readers say it, naming the field and file.
        bad = dance_frames(frames=8)
        bad[3]["people"][0]["pose_keypoints_2d"] = bad[3]["people"][0]["pose_keypoints_2d"][:51]
        self.assertRefused(tc.TransmomoError, "source_file: dance: frame 3",
                           "pose_keypoints_2d has 51 numbers", dance=bad)
        hand_bad = still_frame()
        hand_bad["people"][0]["hand_left_keypoints_2d"] = [1, 2, 3]
        self.assertRefused(tc.TransmomoError, "target_file: still", "hand_left_keypoints_2d",
                           "3 numbers", still=hand_bad)
        self.assertRefused(tc.TransmomoError, "source_file",
                           dance=[{"people": [], "canvas_width": 64, "canvas_height": 64}])
        self.assertRefused(tc.TransmomoError, "target_file: still", "unrecognized keypoint file",
                           still={"foo": 1})
        ours = load_example("walker.json")
        ours["layout"] = "body99"
        self.assertRefused(tc.TransmomoError, "target_file: still", "\"layout\" must be",
                           still=ours)
        ours = load_example("walker.json")
        ours["frames"][2] = ours["frames"][2][:14]
        self.assertRefused(tc.TransmomoError, "source_file: dance: frame 2", "15 joints",
                           dance=ours)
        # No keypoint input at all, or a bad option: before any call.
        self.assertRefused(ValueError, "dance", "empty list", dance=[])
        self.assertRefused(ValueError, "dance", "No such file", dance="/nonexistent/dance.json")
        self.assertRefused(ValueError, "dance", "int", dance=42)
        self.assertRefused(ValueError, "output", "jpeg", output="jpeg")
        self.assertRefused(ValueError, "method", "fastest", method="fastest")
        self.assertRefused(ValueError, "smoothing", "strong", smoothing="strong")
        self.assertRefused(ValueError, "width", width=0)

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


class GroupClips(unittest.TestCase):
    """retarget_group: every person of a duet onto their own body, where they stood."""

    @staticmethod
    def duet(frames=24):
        """POSE_KEYPOINT frames of two dancers: the dance and, to its right, the same dance at
        0.6 times the size, higher in the frame (further back); normalized like the dance."""
        out = []
        for frame in dance_frames(frames=frames):
            front = frame["people"][0]
            back = {"pose_keypoints_2d": [], "face_keypoints_2d": None,
                    "hand_left_keypoints_2d": None, "hand_right_keypoints_2d": None}
            for x, y, c in triples(front["pose_keypoints_2d"]):
                back["pose_keypoints_2d"] += ([0.6 * x + 0.45, 0.6 * y, c] if c > 0
                                              else [0, 0, 0])
            out.append(dict(frame, people=[front, back]))
        return out

    def test_everyone_onto_one_body_keeps_places_and_sizes(self):
        duet = self.duet()
        out = tc.retarget_group(duet, still_frame(), server=_server["address"])
        self.assertEqual(len(out), len(duet))
        self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]), DANCE_CANVAS)
        for frame, source in zip(out, duet):
            self.assertEqual(len(frame["people"]), 2)
            for got, want in zip(frame["people"], source["people"]):
                gx, gy = mid_hip(got["pose_keypoints_2d"])
                wx, wy = mid_hip(want["pose_keypoints_2d"])
                self.assertAlmostEqual(gx, wx, delta=0.01)
                self.assertAlmostEqual(gy, wy, delta=0.01)

        def height(person):
            ys = [p[1] for p in triples(person["pose_keypoints_2d"]) if p[2] > 0]
            return max(ys) - min(ys)

        front, back = out[0]["people"]
        self.assertLess(height(back), 0.8 * height(front))

    def test_a_body_each_or_only_the_named_people(self):
        with tc.Client(_server["address"]) as client:
            client.create_actor("group-actor", still_frame(), overwrite=True)
            each = client.retarget_group(self.duet(), [tc.Actor("group-actor"), still_frame()])
            self.assertEqual([len(f["people"]) for f in each], [2] * 24)
            named = client.retarget_scene(
                client.retarget_scene_request(self.duet(), {1: still_frame()}))
            self.assertEqual([p.track for p in named.people], [1])
            self.assertEqual([p.track for p in named.left_out], [0])
            with self.assertRaises(tc.TransmomoError) as e:
                client.retarget_group(self.duet(), [still_frame()] * 3)
            self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("targets: 3 targets for 2 people", e.exception.details)
            with self.assertRaises(tc.TransmomoError) as e:
                client.retarget_group(self.duet(), {5: still_frame()})
            self.assertIn("track 5 does not exist", e.exception.details)
            with self.assertRaises(ValueError):
                client.retarget_group(self.duet(), {-1: still_frame()})
            with self.assertRaises(ValueError):
                tc.Actor("")


class ReadingInputs(unittest.TestCase):
    """Inputs go to the server as files: it reads and tracks them; the client parses nothing."""

    def test_openpose_node_quirks_and_tracking_by_the_server(self):
        W, H = 512, 512
        body = [v for j in range(18) for v in (0.3 + 0.01 * j, 0.2 + 0.03 * j, 1.0)]
        body[3 * 8:3 * 8 + 2] = [0.32, 0.5]  # the hips below the shoulders: a placeable body
        body[3 * 11:3 * 11 + 2] = [0.38, 0.5]
        quirk = [-1 / W, -1 / H, 1.0] * 21
        small = {"pose_keypoints_2d": [0.1, 0.1, 1.0] * 2 + [0, 0, 0] * 16}
        frames = []
        for t in range(8):
            moved = list(body)
            moved[0::3] = [x + 0.002 * t for x in moved[0::3]]
            frames.append({"people": [small, {"pose_keypoints_2d": moved,
                                              "hand_left_keypoints_2d": quirk,
                                              "face_keypoints_2d": [0.5, 0.5, 1.0] * 70}],
                           "canvas_width": W, "canvas_height": H})
        out = tc.retarget_onto_still(frames, frames[0], server=_server["address"],
                                     method="lifted3d", view="source", smoothing="off")
        self.assertEqual(len(out), 8)
        pose = triples(out[0]["people"][0]["pose_keypoints_2d"])
        self.assertTrue(all(v <= 1.0 for p in pose for v in p[:2]), "normalized like the input")
        # The bigger person was followed (onto itself, in its own view): its nose, not the small
        # figure's at (0.1, 0.1).
        self.assertAlmostEqual(pose[0][0], 0.3, delta=0.02)
        self.assertAlmostEqual(pose[0][1], 0.2, delta=0.02)
        # The OpenPose node's (-1/W, -1/H, 1) hand points are missing, not a hand at the corner.
        self.assertIsNone(out[0]["people"][0]["hand_left_keypoints_2d"])

    def test_path_inputs(self):
        with tempfile.TemporaryDirectory() as tmp:
            pk = os.path.join(tmp, "dance.json")
            with open(pk, "w") as fh:
                json.dump(dance_frames(frames=4), fh)
            out = tc.retarget_onto_still(pk, still_frame(), server=_server["address"])
            self.assertEqual(len(out), 4)
            out = tc.retarget_onto_still(os.path.join(ROOT, "examples", "dancer.json"),
                                         still_frame(), server=_server["address"])
            self.assertEqual(len(out), 120)
            broken = os.path.join(tmp, "broken.json")
            with open(broken, "w") as fh:
                fh.write("[{")
            with self.assertRaises(tc.TransmomoError) as e:
                tc.retarget_onto_still(broken, still_frame(), server=_server["address"])
            self.assertIn(f"source_file: {broken}: not valid JSON", e.exception.details)

    def test_packed_as_files(self):
        pb2, _ = tc.load_stubs()
        f = tc.keypoint_file(dance_frames(frames=2), pb2, origin="dance", fps=24, person=1)
        self.assertEqual((f.name, f.fps, f.person), ("dance", 24.0, 1))
        self.assertEqual(len(json.loads(f.content)), 2)
        self.assertEqual(tc.keypoint_file(b"\x93NUMPY...", pb2).content, b"\x93NUMPY...")
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(ValueError) as e:
                tc.keypoint_file(tmp, pb2, origin="dance")
            self.assertIn("holds no *.json files", str(e.exception))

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


class FoldersAndDetectorFiles(unittest.TestCase):
    """OpenPose folders (sent as tar archives) and single frame files, read by the server."""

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
            out = tc.retarget_onto_still(folder, still_frame(), server=_server["address"])
            self.assertEqual(len(out), 24)
            self.assertEqual((out[0]["canvas_width"], out[0]["canvas_height"]), STILL_CANVAS)
            x, y, c = out[0]["people"][0]["pose_keypoints_2d"][:3]
            self.assertEqual(c, 1.0)
            self.assertGreater(max(x, y), 1.0)  # pixels in, pixels out
            # A frame file the server's reader refuses: its message, naming the file.
            bad = os.path.join(tmp, "bad.json")
            with open(bad, "w") as fh:
                json.dump({"people": [{"pose_keypoints_2d": [1, 2, 3]}]}, fh)
            with self.assertRaises(tc.TransmomoError) as e:
                tc.retarget_onto_still(bad, still_frame(), server=_server["address"])
            self.assertIn("bad.json", e.exception.details)

    def test_treadmill_openpose_frame_as_still(self):
        if not os.path.isdir(TREADMILL):
            self.skipTest(f"no real data at {TREADMILL} (set TRANSMOMO_DATA)")
        clips = sorted(os.listdir(TREADMILL))
        still_path = os.path.join(TREADMILL, clips[0], sorted(os.listdir(
            os.path.join(TREADMILL, clips[0])))[0])
        dance = os.path.join(ROOT, "examples", "dancer.json")
        with tc.Client(_server["address"]) as client:
            out = client.retarget_onto_still(dance, still_path)
            pngs = client.retarget_onto_still(dance, still_path, output="png")
        self.assertEqual(len(out), 120)
        canvas = (out[0]["canvas_width"], out[0]["canvas_height"])  # the still's, guessed
        self.assertIn(canvas, [(640, 480), (1280, 720), (1920, 1080)])
        body = triples(out[0]["people"][0]["pose_keypoints_2d"])
        self.assertTrue(all(c == 1.0 for _, _, c in body[:14]))
        self.assertEqual(len(pngs), 120)
        self.assertEqual(struct.unpack(">II", pngs[0][16:24]), canvas)

    def test_treadmill_openpose_folder_dance(self):
        if not os.path.isdir(TREADMILL):
            self.skipTest(f"no real data at {TREADMILL} (set TRANSMOMO_DATA)")
        clips = sorted(os.listdir(TREADMILL))
        folder = os.path.join(TREADMILL, clips[0])  # BODY_25 + hands, one file a frame
        files = [n for n in os.listdir(folder) if n.endswith(".json")]
        frames = tc.retarget_onto_still(folder, still_frame(), server=_server["address"],
                                        fps=23.976)
        self.assertEqual(len(frames), len(files))
        self.assertEqual((frames[0]["canvas_width"], frames[0]["canvas_height"]), STILL_CANVAS)
        with_hands = sum(1 for f in frames if f["people"] and
                         f["people"][0]["hand_left_keypoints_2d"] is not None)
        self.assertGreater(with_hands, len(frames) // 2)


if __name__ == "__main__":
    unittest.main()
