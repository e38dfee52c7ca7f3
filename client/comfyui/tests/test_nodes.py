"""The ComfyUI node pack (client/comfyui/transmomo_comfyui) as ComfyUI uses it: the folder copied
into a custom_nodes folder and loaded the way ComfyUI loads one (a module named after the
folder, from its __init__.py, registered in sys.modules before it runs), every node's
declaration checked, and each node's function called with POSE_KEYPOINT frames against a real
server: DWPose-like frames made here, and the real treadmill clip (hands included) with one
real frame as the still when ../shared/data is there. IMAGE batches are checked with torch.

Run by scripts/ci/python-wheel-test.sh against the installed transmomo-client wheel; the
environment it reads: client/python/tests/fixtures.py.
"""

import importlib.util
import inspect
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python", "tests"))  # fixtures.py

from fixtures import (CLI_BIN, CLI_MISSING, STILL_CANVAS, TREADMILL, RunningServer,  # noqa: E402
                      dance_frames, still_frame)

PACK = os.path.normpath(os.path.join(HERE, "..", "transmomo_comfyui"))
_state = {}


def load_like_comfyui(module_path):
    """ComfyUI's custom-node loading of a folder: spec from its __init__.py under the folder's
    name, the module put in sys.modules, then run; NODE_CLASS_MAPPINGS makes it a node pack."""
    name = os.path.basename(module_path)
    spec = importlib.util.spec_from_file_location(name, os.path.join(module_path, "__init__.py"))
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def setUpModule():
    _state["server"] = RunningServer()
    _state["custom_nodes"] = tempfile.mkdtemp(prefix="transmomo-custom-nodes-")
    shutil.copytree(PACK, os.path.join(_state["custom_nodes"], "transmomo_comfyui"))
    _state["pack"] = load_like_comfyui(os.path.join(_state["custom_nodes"], "transmomo_comfyui"))


def tearDownModule():
    if "server" in _state:
        _state["server"].stop()
    shutil.rmtree(_state.get("custom_nodes", ""), ignore_errors=True)


def node(name):
    return _state["pack"].NODE_CLASS_MAPPINGS[name]()


def server():
    return _state["server"].address


def pixels_near(image, rgb, tolerance=0.02):
    """How many pixels of an IMAGE batch lie within `tolerance` of the colour `rgb` (0..1)."""
    return int((torch.abs(image - torch.tensor(rgb)).amax(dim=-1) <= tolerance).sum())


class Declarations(unittest.TestCase):
    def test_every_node_declares_what_comfyui_reads(self):
        pack = _state["pack"]
        self.assertEqual(set(pack.NODE_CLASS_MAPPINGS),
                         {"TransmomoRetargetPose", "TransmomoRenderOpenPose",
                          "TransmomoStoreActor"})
        self.assertEqual(set(pack.NODE_DISPLAY_NAME_MAPPINGS), set(pack.NODE_CLASS_MAPPINGS))
        for name, cls in pack.NODE_CLASS_MAPPINGS.items():
            with self.subTest(node=name):
                types = cls.INPUT_TYPES()
                self.assertIn("required", types)
                self.assertLessEqual(set(types), {"required", "optional"})
                params = inspect.signature(getattr(cls, cls.FUNCTION)).parameters
                for group, inputs in types.items():
                    for input_name, spec in inputs.items():
                        self.assertIsInstance(spec, tuple, input_name)
                        kind = spec[0]
                        self.assertTrue(isinstance(kind, str) or (
                            isinstance(kind, list) and kind and
                            all(isinstance(k, str) for k in kind)), input_name)
                        if len(spec) > 1:
                            self.assertIsInstance(spec[1], dict, input_name)
                            if isinstance(kind, list) and "default" in spec[1]:
                                self.assertIn(spec[1]["default"], kind, input_name)
                        self.assertIn(input_name, params, f"{cls.FUNCTION} takes {input_name}")
                        if group == "optional":
                            self.assertIsNot(params[input_name].default,
                                             inspect.Parameter.empty, input_name)
                self.assertIsInstance(cls.RETURN_TYPES, tuple)
                self.assertTrue(all(isinstance(t, str) for t in cls.RETURN_TYPES))
                self.assertEqual(len(cls.RETURN_NAMES), len(cls.RETURN_TYPES))
                self.assertTrue(callable(getattr(cls, cls.FUNCTION)))
                self.assertEqual(cls.CATEGORY, "transmomo")
        self.assertEqual(pack.NODE_CLASS_MAPPINGS["TransmomoRenderOpenPose"].RETURN_TYPES,
                         ("IMAGE",))
        self.assertEqual(pack.NODE_CLASS_MAPPINGS["TransmomoRetargetPose"].RETURN_TYPES,
                         ("POSE_KEYPOINT",))


class Workflow(unittest.TestCase):
    """docs/comfyui-workflow.json (API format) stays runnable against the nodes' declarations."""

    def test_the_documented_workflow_matches_the_nodes(self):
        with open(os.path.join(HERE, "..", "..", "..", "docs", "comfyui-workflow.json")) as fh:
            workflow = json.load(fh)
        pack = _state["pack"]
        ours = {k: v for k, v in workflow.items() if v["class_type"].startswith("Transmomo")}
        self.assertEqual({v["class_type"] for v in ours.values()},
                         {"TransmomoRetargetPose", "TransmomoRenderOpenPose"})
        for key, entry in ours.items():
            with self.subTest(node=key):
                types = pack.NODE_CLASS_MAPPINGS[entry["class_type"]].INPUT_TYPES()
                declared = {**types["required"], **types.get("optional", {})}
                self.assertLessEqual(set(types["required"]), set(entry["inputs"]))
                self.assertLessEqual(set(entry["inputs"]), set(declared))
                for name, value in entry["inputs"].items():
                    if isinstance(value, list):  # a link: [node id, output index]
                        self.assertIn(value[0], workflow, name)
                    elif isinstance(declared[name][0], list):
                        self.assertIn(value, declared[name][0], name)


class Nodes(unittest.TestCase):
    def check_openpose_batch(self, image, frames, width, height):
        self.assertEqual(tuple(image.shape), (frames, height, width, 3))
        self.assertEqual(image.dtype, torch.float32)
        self.assertGreaterEqual(float(image.min()), 0.0)
        self.assertLessEqual(float(image.max()), 1.0)
        black = pixels_near(image, (0.0, 0.0, 0.0))
        self.assertGreater(black, 0.9 * image.numel() / 3, "a black canvas")
        self.assertGreater(pixels_near(image, (1.0, 0.0, 0.0)), 0, "the nose's red")
        self.assertGreater(pixels_near(image, (1.0, 85 / 255, 0.0)), 0, "the neck's orange")

    def test_retarget_onto_a_photo_then_render(self):
        dance = dance_frames()
        (poses,) = node("TransmomoRetargetPose").retarget(
            dance, "auto", "target", "auto", 0.0, server(), reference=[still_frame()])
        self.assertEqual(len(poses), len(dance))
        self.assertEqual((poses[0]["canvas_width"], poses[0]["canvas_height"]), STILL_CANVAS)
        self.assertIsNotNone(poses[0]["people"][0]["hand_left_keypoints_2d"])
        json.dumps(poses)  # POSE_KEYPOINT stays plain JSON
        (image,) = node("TransmomoRenderOpenPose").render(poses, 0, 0, server())
        self.check_openpose_batch(image, len(dance), *STILL_CANVAS)
        self.assertGreater(pixels_near(image, (0.0, 0.0, 1.0)), 0, "hand points in blue")
        self.assertGreater(pixels_near(image, (1.0, 1.0, 1.0)), 0, "face points in white")
        (small,) = node("TransmomoRenderOpenPose").render(poses[:3], 256, 320, server())
        self.assertEqual(tuple(small.shape), (3, 320, 256, 3))

    def test_an_actor_stored_once_and_reused(self):
        (actor,) = node("TransmomoStoreActor").store(
            [still_frame()], "comfy-photo", True, "auto", server())
        self.assertEqual(actor, "comfy-photo")
        (by_actor,) = node("TransmomoRetargetPose").retarget(
            dance_frames(12), "auto", "target", "auto", 0.0, server(), actor=actor)
        (by_photo,) = node("TransmomoRetargetPose").retarget(
            dance_frames(12), "auto", "target", "auto", 0.0, server(),
            reference=[still_frame()])
        self.assertEqual(len(by_actor), 12)
        a = by_actor[5]["people"][0]["pose_keypoints_2d"]
        b = by_photo[5]["people"][0]["pose_keypoints_2d"]
        self.assertLess(max(abs(x - y) for x, y in zip(a, b)), 1e-3)

    def test_a_bad_input_reaches_the_user_as_the_servers_message(self):
        dance = dance_frames(12)
        for frame in dance:  # the right wrist never found
            frame["people"][0]["pose_keypoints_2d"][12:15] = [0, 0, 0]
        with self.assertRaises(Exception) as e:
            node("TransmomoRetargetPose").retarget(dance, "auto", "target", "auto", 0.0,
                                                   server(), reference=[still_frame()])
        message = str(e.exception)
        self.assertIn("INVALID_ARGUMENT", message)
        self.assertIn("RWrist", message)
        self.assertIsNone(e.exception.__cause__)
        self.assertTrue(e.exception.__suppress_context__, "no gRPC traceback chained")
        with self.assertRaises(Exception) as e:
            node("TransmomoRetargetPose").retarget(dance, "auto", "target", "auto", 0.0,
                                                   server())
        self.assertIn("connect exactly one of reference", str(e.exception))

    def test_no_server_says_where_it_looked(self):
        with self.assertRaises(Exception) as e:
            node("TransmomoRenderOpenPose").render([still_frame()], 0, 0, "127.0.0.1:1")
        self.assertIn("no server answered at 127.0.0.1:1", str(e.exception))

    def test_the_real_treadmill_clip_with_hands_onto_one_real_frame(self):
        if CLI_BIN is None:
            self.skipTest(CLI_MISSING)
        if not os.path.isdir(TREADMILL):
            self.skipTest(f"no real data at {TREADMILL} (set TRANSMOMO_DATA)")
        clips = sorted(os.listdir(TREADMILL))
        with tempfile.TemporaryDirectory() as tmp:
            def pose_keypoint(path, name):  # what a DWPose node would hand over
                out = os.path.join(tmp, name + ".pose.json")
                subprocess.run([CLI_BIN, "convert", path, "--out", out, "--quiet"], check=True)
                with open(out) as fh:
                    return json.load(fh)
            dance = pose_keypoint(os.path.join(TREADMILL, clips[0]), "dance")
            still_dir = os.path.join(TREADMILL, clips[-1])
            still = pose_keypoint(os.path.join(still_dir, sorted(os.listdir(still_dir))[0]),
                                  "still")
        self.assertEqual(len(still), 1)
        self.assertTrue(any(f["people"] and f["people"][0]["hand_left_keypoints_2d"]
                            for f in dance), "the treadmill clip has hands")
        (poses,) = node("TransmomoRetargetPose").retarget(
            dance, "auto", "target", "auto", 0.0, server(), reference=still)
        self.assertEqual(len(poses), len(dance))
        canvas = (still[0]["canvas_width"], still[0]["canvas_height"])
        self.assertEqual((poses[0]["canvas_width"], poses[0]["canvas_height"]), canvas)
        with_hands = sum(1 for f in poses
                         if f["people"] and f["people"][0]["hand_left_keypoints_2d"])
        self.assertGreater(with_hands, len(poses) // 2)
        (image,) = node("TransmomoRenderOpenPose").render(poses[:8], 0, 0, server())
        self.check_openpose_batch(image, 8, *canvas)


if __name__ == "__main__":
    unittest.main()
