"""Pose inputs and outputs of the Python client: POSE_KEYPOINT frames (ComfyUI's
controlnet_aux DWPose / OpenPose nodes), our "transmomo.keypoints/1" JSON clips, and any other
detector file through the ``transmomo convert`` CLI.

Everything is read into a ``Clip``: pixels of a ``width`` x ``height`` frame, one body per
frame in a named joint layout (docs/formats.md), optional hands ([21 x [x, y, c]] per frame)
and face ([68 or 70 x [x, y, c]] per frame), missing points (0, 0, 0). The rules follow the C++
reader of POSE_KEYPOINT (formats/pose_keypoint.h):

* POSE_KEYPOINT: a list of frames ``{"people": [...], "canvas_width": W, "canvas_height": H}``
  (one frame object alone is a one-frame clip); each person ``pose_keypoints_2d`` (18 x 3
  numbers, OpenPose COCO-18), ``hand_left_keypoints_2d`` / ``hand_right_keypoints_2d`` (21 x 3)
  and ``face_keypoints_2d`` (70 or 68 x 3), each possibly null or []. Coordinates are normalized
  to the canvas when at least one point is present and every present |x| and |y| (all frames,
  people and parts) is <= 1, else pixels; normalized coordinates are multiplied by the canvas.
  In a normalized clip a hand or face point with x and y both in [-1/64, 0) is missing (the
  OpenPose node writes its missing points as (-1/W, -1/H, 1)). Confidences are clipped to
  [0, 1]. Every frame must have the same canvas. Several people: the largest-times-most-confident
  person of the first frame with people is followed, then in each later frame the one nearest
  to the last pose found (sharing at least half of its points, within half its box diagonal);
  a frame where nobody matches has all points missing.
* Our JSON: ``{"format": "transmomo.keypoints/1", "layout", "width", "height", "fps",
  "frames": [[[x, y, c] per joint] per frame]}`` with optional "hand_left", "hand_right",
  "face" (frames x points x [x, y, c]) and "normalized_input" (true when the clip came from
  normalized coordinates; the CLI's convert writes it).

A point is missing when its confidence is under 0.05, it lies at exactly (0, 0), or a value is
not finite (the server's rule).
"""

import json
import math
import os
import shutil
import subprocess
import tempfile

OUR_FORMAT = "transmomo.keypoints/1"

# Our JSON's layout names: (JointLayout enum value, joints).
LAYOUTS = {
    "transmomo15": (1, 15),
    "body25": (2, 25),
    "coco17": (3, 17),
    "body25b": (4, 25),
    "coco18": (5, 18),
    "mediapipe33": (6, 33),
}
LAYOUT_NAMES = {v[0]: k for k, v in LAYOUTS.items()}

HAND_POINTS = 21
FACE_POINTS = (68, 70)
COCO18_JOINTS = 18
# COCO-18 point i is BODY_25 joint BODY25_OF_COCO18[i].
BODY25_OF_COCO18 = (0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)
_QUIRK_LIMIT = 1.0 / 64  # the OpenPose node's missing hand / face points lie within


def is_missing(x, y, c):
    """The server's rule: confidence under 0.05, exactly (0, 0), or not finite."""
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(c)):
        return True
    return c < 0.05 or (x == 0 and y == 0)


class Clip:
    """A pose clip in pixels: ``frames`` [T][J][3] in ``layout`` (a key of LAYOUTS);
    ``hand_left`` / ``hand_right`` [T][21][3] or None; ``face`` [T][68 or 70][3] or None;
    ``normalized_input`` when it was read from coordinates normalized to the frame."""

    def __init__(self, layout, width, height, fps, frames, hand_left=None, hand_right=None,
                 face=None, normalized_input=False):
        self.layout = layout
        self.width = width
        self.height = height
        self.fps = fps
        self.frames = frames
        self.hand_left = hand_left
        self.hand_right = hand_right
        self.face = face
        self.normalized_input = normalized_input

    def __len__(self):
        return len(self.frames)

    def to_proto(self, pb2):
        """The clip as a transmomo.v1.KeypointSequence."""
        seq = pb2.KeypointSequence(
            layout=LAYOUTS[self.layout][0], frames=len(self.frames),
            joints=LAYOUTS[self.layout][1], width=int(self.width), height=int(self.height),
            fps=float(self.fps))
        seq.data.extend(_flat(self.frames))
        if self.hand_left is not None:
            seq.hand_left.extend(_flat(self.hand_left))
        if self.hand_right is not None:
            seq.hand_right.extend(_flat(self.hand_right))
        if self.face is not None:
            seq.face.extend(_flat(self.face))
        return seq


def _flat(frames):
    return [float(v) for frame in frames for p in frame for v in p]


def _number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _triples(numbers, where, allowed_points):
    """A flat POSE_KEYPOINT array as [[x, y, c], ...]; None for null or []."""
    if numbers is None or (isinstance(numbers, list) and not numbers):
        return None
    if not isinstance(numbers, list):
        raise ValueError(f"{where} must be a list of numbers or null, got "
                         f"{type(numbers).__name__}")
    allowed = " or ".join(f"{n * 3} ({n} points x (x, y, c))" for n in allowed_points)
    if len(numbers) not in [n * 3 for n in allowed_points]:
        raise ValueError(f"{where} has {len(numbers)} numbers; expected {allowed}")
    for i, v in enumerate(numbers):
        if not _number(v):
            raise ValueError(f"{where}[{i}] is {json.dumps(v)}, not a number")
    return [[float(numbers[i]), float(numbers[i + 1]), float(numbers[i + 2])]
            for i in range(0, len(numbers), 3)]


def _canvas_side(frame, key, where):
    v = frame.get(key)
    if v is None:
        raise ValueError(f"{where} has no {key} (POSE_KEYPOINT frames carry canvas_width and "
                         "canvas_height)")
    if not _number(v) or v < 1 or v != math.floor(v):
        raise ValueError(f"{where}: {key} must be a positive whole number of pixels, got "
                         f"{json.dumps(v)}")
    return int(v)


def looks_like_pose_keypoint(obj):
    """A POSE_KEYPOINT frame object or a list whose first element is one."""
    first = obj[0] if isinstance(obj, list) and obj else obj
    return isinstance(first, dict) and ("people" in first or "animals" in first) and \
        "canvas_width" in first


def _box(body):
    pts = [p for p in body if not is_missing(*p)]
    if not pts:
        return None
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    return min(xs), min(ys), max(xs), max(ys), sum(p[2] for p in pts) / len(pts), len(pts)


def _track(bodies_per_frame, person=0):
    """The index of the followed person in each frame (None where not found)."""
    chosen = [None] * len(bodies_per_frame)
    last = None
    for f, bodies in enumerate(bodies_per_frame):
        if last is None:
            ranked = []
            for i, b in enumerate(bodies):
                box = _box(b)
                if box is not None:
                    area = max(box[2] - box[0], 1.0) * max(box[3] - box[1], 1.0)
                    ranked.append((-(area * box[4]), i))
            if not ranked:
                continue
            ranked.sort()
            if person >= len(ranked):
                raise ValueError(f"person {person} was asked for (0 = the main one), but the "
                                 f"first frame with people (frame {f}) has only {len(ranked)}")
            chosen[f] = ranked[person][1]
            last = bodies[chosen[f]]
            continue
        box = _box(last)
        diag = max(math.hypot(box[2] - box[0], box[3] - box[1]), 1.0)
        last_present = [j for j, p in enumerate(last) if not is_missing(*p)]
        best = None
        for i, b in enumerate(bodies):
            shared = [j for j in last_present if not is_missing(*b[j])]
            if 2 * len(shared) < len(last_present) or not shared:
                continue
            d = sum(math.hypot(b[j][0] - last[j][0], b[j][1] - last[j][1])
                    for j in shared) / len(shared) / diag
            if d <= 0.5 and (best is None or d < best[0]):
                best = (d, i)
        if best is not None:
            chosen[f] = best[1]
            last = bodies[best[1]]
    return chosen


def clip_from_pose_keypoint(obj, fps=30.0, origin="POSE_KEYPOINT", person=0):
    """The Clip (layout coco18, with hands and face) of POSE_KEYPOINT frames: a list of frame
    dicts, or one frame dict. ValueError naming the frame and field for bad input."""
    frames = obj if isinstance(obj, list) else [obj]
    if not frames:
        raise ValueError(f"{origin}: a POSE_KEYPOINT list without frames")
    width = height = None
    bodies_per_frame, parts_per_frame = [], []
    for f, frame in enumerate(frames):
        where = f"{origin}: frame {f}"
        if not isinstance(frame, dict):
            raise ValueError(f"{where} is {type(frame).__name__}, not a POSE_KEYPOINT frame "
                             "object {\"people\": [...], \"canvas_width\", \"canvas_height\"}")
        if "people" not in frame and "animals" in frame:
            raise ValueError(f"{where} holds \"animals\" (an AnimalPose / AP10K pose), not "
                             "\"people\": give the human pose (DWPose or OpenPose node)")
        people = frame.get("people")
        if not isinstance(people, list):
            raise ValueError(f"{where} has no \"people\" list")
        w = _canvas_side(frame, "canvas_width", where)
        h = _canvas_side(frame, "canvas_height", where)
        if f == 0:
            width, height = w, h
        elif (w, h) != (width, height):
            raise ValueError(f"{origin}: frame {f} has canvas {w}x{h}, frame 0 {width}x{height} "
                             "(one canvas size per clip)")
        bodies, parts = [], []
        for i, p in enumerate(people):
            who = f"{where}: people[{i}]"
            if not isinstance(p, dict):
                raise ValueError(f"{who} is not an object")
            body = _triples(p.get("pose_keypoints_2d"), f"{who}.pose_keypoints_2d",
                            (COCO18_JOINTS,))
            if body is None:
                continue  # a person without body numbers
            bodies.append(body)
            parts.append({
                "hand_left": _triples(p.get("hand_left_keypoints_2d"),
                                      f"{who}.hand_left_keypoints_2d", (HAND_POINTS,)),
                "hand_right": _triples(p.get("hand_right_keypoints_2d"),
                                       f"{who}.hand_right_keypoints_2d", (HAND_POINTS,)),
                "face": _triples(p.get("face_keypoints_2d"), f"{who}.face_keypoints_2d",
                                 (70, 68)),
            })
        bodies_per_frame.append(bodies)
        parts_per_frame.append(parts)

    # Normalized or pixels: decided over every present point of the clip.
    every = [pt for bodies in bodies_per_frame for b in bodies for pt in b]
    every += [pt for parts in parts_per_frame for p in parts for part in p.values() if part
              for pt in part]
    present = [pt for pt in every if not is_missing(*pt)]
    normalized = bool(present) and all(abs(pt[0]) <= 1 and abs(pt[1]) <= 1 for pt in present)

    def clean(points, is_part):
        out = []
        for x, y, c in points:
            if normalized and is_part and -_QUIRK_LIMIT <= x < 0 and -_QUIRK_LIMIT <= y < 0:
                out.append([0.0, 0.0, 0.0])
                continue
            if is_missing(x, y, c):
                out.append([0.0, 0.0, 0.0])
                continue
            c = min(max(c, 0.0), 1.0)
            out.append([x * width, y * height, c] if normalized else [x, y, c])
        return out

    bodies_per_frame = [[clean(b, False) for b in bodies] for bodies in bodies_per_frame]
    chosen = _track(bodies_per_frame, person)
    if all(i is None for i in chosen):
        raise ValueError(f"{origin}: no person with a body point in any of its {len(frames)} "
                         "frames")
    data, hands = [], {"hand_left": [], "hand_right": []}
    face, face_points = [], None
    for f, i in enumerate(chosen):
        if i is None:
            data.append([[0.0, 0.0, 0.0]] * COCO18_JOINTS)
            parts = {}
        else:
            data.append(bodies_per_frame[f][i])
            parts = parts_per_frame[f][i]
        for key in hands:
            part = parts.get(key)
            hands[key].append(clean(part, True) if part else None)
        fc = parts.get("face")
        if fc:
            face_points = max(face_points or 0, len(fc))
        face.append(clean(fc, True) if fc else None)

    def fill(part_frames, points):
        if all(p is None for p in part_frames):
            return None
        out = []
        for p in part_frames:
            p = p or []
            out.append(p + [[0.0, 0.0, 0.0]] * (points - len(p)))  # missing; 68 -> 70 pupils
        return out

    return Clip("coco18", width, height, float(fps), data,
                hand_left=fill(hands["hand_left"], HAND_POINTS),
                hand_right=fill(hands["hand_right"], HAND_POINTS),
                face=fill(face, face_points or 70), normalized_input=normalized)


def _points(value, where, count=None):
    """frames x points x [x, y, c] (every frame `count` points, or the first frame's)."""
    if not isinstance(value, list):
        raise ValueError(f"{where} must be a list of frames, got {type(value).__name__}")
    out = []
    for f, frame in enumerate(value):
        if not isinstance(frame, list) or (count is not None and len(frame) != count):
            n = len(frame) if isinstance(frame, list) else type(frame).__name__
            raise ValueError(f"{where} frame {f} has {n} points; expected {count} [x, y, c]")
        row = []
        for k, p in enumerate(frame):
            if not (isinstance(p, list) and len(p) == 3 and all(_number(v) for v in p)):
                raise ValueError(f"{where} frame {f} point {k} must be [x, y, c], got "
                                 f"{json.dumps(p)}")
            row.append([float(p[0]), float(p[1]), float(p[2])])
        out.append(row)
    return out


def clip_from_our_json(obj, origin="clip"):
    """The Clip of our "transmomo.keypoints/1" JSON (a dict). ValueError for bad input."""
    if not isinstance(obj, dict) or obj.get("format") != OUR_FORMAT:
        raise ValueError(f"{origin}: not our JSON clip (\"format\": \"{OUR_FORMAT}\")")
    layout = obj.get("layout", "transmomo15")
    if layout not in LAYOUTS:
        raise ValueError(f"{origin}: unknown layout {json.dumps(layout)}; use one of "
                         f"{', '.join(LAYOUTS)}")
    sizes = {}
    for key in ("width", "height"):
        v = obj.get(key)
        if not _number(v) or v < 1 or v != math.floor(v):
            raise ValueError(f"{origin}: \"{key}\" must be a positive whole number of pixels, "
                             f"got {json.dumps(v)}")
        sizes[key] = int(v)
    fps = obj.get("fps", 30.0)
    if not _number(fps) or not fps > 0:
        raise ValueError(f"{origin}: \"fps\" must be a positive number, got {json.dumps(fps)}")
    if "frames" not in obj:
        raise ValueError(f"{origin}: no \"frames\"")
    frames = _points(obj["frames"], f"{origin}: \"frames\"", LAYOUTS[layout][1])
    parts = {}
    for key, counts in (("hand_left", (HAND_POINTS,)), ("hand_right", (HAND_POINTS,)),
                        ("face", FACE_POINTS)):
        v = obj.get(key)
        if v is None:
            parts[key] = None
            continue
        if not isinstance(v, list) or len(v) != len(frames):
            raise ValueError(f"{origin}: \"{key}\" must be a list of {len(frames)} frames (one "
                             "per frame of \"frames\")")
        n = len(v[0]) if v and isinstance(v[0], list) else None
        if n not in counts:
            raise ValueError(f"{origin}: \"{key}\" frame 0 has {n} points; expected "
                             f"{' or '.join(map(str, counts))}")
        parts[key] = _points(v, f"{origin}: \"{key}\"", n)
    normalized = obj.get("normalized_input", False)
    if not isinstance(normalized, bool):
        raise ValueError(f"{origin}: \"normalized_input\" must be true or false")
    return Clip(layout, sizes["width"], sizes["height"], float(fps), frames,
                normalized_input=normalized, **parts)


def find_cli(cli=None):
    """The transmomo CLI: ``cli``, else $TRANSMOMO_CLI, else transmomo on PATH; None if none."""
    for candidate in (cli, os.environ.get("TRANSMOMO_CLI")):
        if candidate:
            return candidate
    return shutil.which("transmomo")


def clip_via_cli(path, cli=None, origin="clip", extra_args=()):
    """The Clip of any detector file the CLI reads (``transmomo convert PATH --out X.json``)."""
    exe = find_cli(cli)
    if exe is None:
        raise ValueError(f"{origin}: {path} is not POSE_KEYPOINT or our JSON, and reading it "
                         "needs the transmomo CLI: pass cli=, set TRANSMOMO_CLI or put "
                         "transmomo on PATH")
    with tempfile.TemporaryDirectory(prefix="transmomo-convert-") as tmp:
        out = os.path.join(tmp, "clip.json")
        cmd = [exe, "convert", os.fspath(path), "--out", out, "--quiet", *extra_args]
        try:
            run = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise ValueError(f"{origin}: could not run the transmomo CLI {exe}: {e}") from e
        if run.returncode != 0 or not os.path.exists(out):
            msg = (run.stderr or run.stdout).strip() or f"exit status {run.returncode}"
            raise ValueError(f"{origin}: {path}: transmomo convert failed: {msg}")
        with open(out) as fh:
            return clip_from_our_json(json.load(fh), origin=f"{origin} ({path})")


def load_clip(value, *, origin="clip", cli=None, fps=30.0, person=0):
    """The Clip of any accepted input:

    * a list of POSE_KEYPOINT frame dicts, or one frame dict;
    * our JSON clip as a dict;
    * a Clip (returned as it is);
    * a path (str or os.PathLike) of a POSE_KEYPOINT or our JSON file, read here, or of any
      other file or folder the CLI reads (OpenPose JSON folders and frame files, COCO results,
      COCO-WholeBody, MediaPipe, .npy), converted with ``transmomo convert``.

    ``fps``: the rate of POSE_KEYPOINT input (which has none). ``person``: which person to
    follow in POSE_KEYPOINT frames with several people (0 = the main one). ValueError, starting
    with ``origin``, for anything else or malformed input.
    """
    if isinstance(value, Clip):
        return value
    if isinstance(value, (str, os.PathLike)):
        path = os.fspath(value)
        if not os.path.exists(path):
            raise ValueError(f"{origin}: {path}: no such file or folder")
        if os.path.isfile(path) and path.lower().endswith(".json"):
            try:
                with open(path) as fh:
                    obj = json.load(fh)
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
                raise ValueError(f"{origin}: {path}: not a readable JSON file: {e}") from e
            if looks_like_pose_keypoint(obj):
                return clip_from_pose_keypoint(obj, fps=fps, origin=f"{origin} ({path})",
                                               person=person)
            if isinstance(obj, dict) and obj.get("format") == OUR_FORMAT:
                return clip_from_our_json(obj, origin=f"{origin} ({path})")
        return clip_via_cli(path, cli=cli, origin=origin,
                            extra_args=("--person", str(person)) if person else ())
    if isinstance(value, dict):
        if value.get("format") == OUR_FORMAT:
            return clip_from_our_json(value, origin=origin)
        if "people" in value or "animals" in value:
            return clip_from_pose_keypoint(value, fps=fps, origin=origin, person=person)
        raise ValueError(f"{origin}: a dict that is neither a POSE_KEYPOINT frame "
                         "({\"people\", \"canvas_width\", \"canvas_height\"}) nor our JSON clip "
                         f"(\"format\": \"{OUR_FORMAT}\"); its keys: {sorted(value)[:8]}")
    if isinstance(value, (list, tuple)):
        if not value:
            raise ValueError(f"{origin}: an empty list (POSE_KEYPOINT frames were expected)")
        return clip_from_pose_keypoint(list(value), fps=fps, origin=origin, person=person)
    raise ValueError(f"{origin}: {type(value).__name__} is not an accepted input (POSE_KEYPOINT "
                     "frames, our JSON clip dict, or a path of a file the CLI reads)")


def pose_keypoint_frames(seq, *, normalized, width=None, height=None):
    """POSE_KEYPOINT frames of a transmomo.v1.KeypointSequence (BODY_25 whole body with hands
    and face, or our 15 joints): one person per frame, the body as COCO-18, hands as they come,
    a face as 70 points (a 68-point face gets (0, 0, 0) pupils); present points (x, y, 1.0),
    missing ones (0, 0, 0); a part without any point in a frame is null, a frame with no point
    at all has "people": []. Canvas = width x height (default the sequence's frame; the poses
    are scaled to it, x by the width ratio, y by the height ratio). ``normalized``: coordinates
    divided by the canvas (rounded to 1e-6; a point more than a canvas off it is written
    missing), else pixels (rounded to 0.001)."""
    T, J = seq.frames, seq.joints
    W = int(width or seq.width)
    H = int(height or seq.height)
    sx, sy = W / seq.width, H / seq.height
    data = list(seq.data)
    if J not in (15, 25) or len(data) != T * J * 3:
        raise ValueError(f"unexpected response sequence: {J} joints, {len(data)} numbers for "
                         f"{T} frames")
    hands = {k: list(getattr(seq, k)) for k in ("hand_left", "hand_right")}
    face = list(seq.face)
    face_points = len(face) // (3 * T) if T and face else 0

    def write(points):
        out, any_found = [], False
        for x, y, c in points:
            if is_missing(x, y, c):
                out += [0, 0, 0]
                continue
            x, y = x * sx, y * sy
            if normalized:
                x, y = x / W, y / H
                if abs(x) > 1 or abs(y) > 1:
                    out += [0, 0, 0]
                    continue
                out += [round(x, 6), round(y, 6), 1.0]
            else:
                out += [round(x, 3), round(y, 3), 1.0]
            any_found = True
        return out, any_found

    def triples(flat, t, n):
        base = t * n * 3
        return [flat[base + 3 * k: base + 3 * k + 3] for k in range(n)]

    frames = []
    for t in range(T):
        body = triples(data, t, J)
        coco = [body[j] if j < J else [0.0, 0.0, 0.0] for j in BODY25_OF_COCO18]
        pose, any_point = write(coco)
        person = {"pose_keypoints_2d": pose}
        if face_points:
            pts, found = write(triples(face, t, face_points))
            person["face_keypoints_2d"] = pts + [0, 0, 0] * (70 - face_points) if found else None
            any_point = any_point or found
        else:
            person["face_keypoints_2d"] = None
        for key, out_key in (("hand_left", "hand_left_keypoints_2d"),
                             ("hand_right", "hand_right_keypoints_2d")):
            if len(hands[key]) == T * HAND_POINTS * 3:
                pts, found = write(triples(hands[key], t, HAND_POINTS))
                person[out_key] = pts if found else None
                any_point = any_point or found
            else:
                person[out_key] = None
        frames.append({"people": [person] if any_point else [], "canvas_width": W,
                       "canvas_height": H})
    return frames
