"""What the Python client sends and gets back as poses.

* ``keypoint_file``: any keypoint input as a transmomo.v1.KeypointFile, the bytes of a file.
  The server reads every format itself, with the readers of the ``transmomo`` CLI (docs/api.md,
  "Keypoint files in requests"): ComfyUI's POSE_KEYPOINT, our "transmomo.keypoints/1" JSON,
  OpenPose frame files and folders, COCO and COCO-WholeBody results, MediaPipe, NumPy ``.npy``;
  it also tracks the person to follow. Nothing is parsed here.
* ``pose_keypoint_frames``: the server's KeypointSequence as POSE_KEYPOINT frames;
  ``scene_pose_keypoint_frames``: a RetargetScene answer's people as POSE_KEYPOINT frames.
"""

import io
import json
import math
import os
import tarfile
from typing import Any, List, Optional

# COCO-18 point i is BODY_25 joint BODY25_OF_COCO18[i].
BODY25_OF_COCO18 = (0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)
HAND_POINTS = 21


def is_missing(x: float, y: float, c: float) -> bool:
    """The server's rule: confidence under 0.05, exactly (0, 0), or not finite."""
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(c)):
        return True
    return c < 0.05 or (x == 0 and y == 0)


def _json_value(v):
    """JSON for the numbers of NumPy or torch that POSE_KEYPOINT lists may hold."""
    if hasattr(v, "tolist"):
        return v.tolist()
    raise TypeError(f"{type(v).__name__} is not JSON")


def _folder_as_tar(folder: str, origin: str) -> bytes:
    names = sorted(n for n in os.listdir(folder)
                   if n.lower().endswith(".json") and os.path.isfile(os.path.join(folder, n)))
    if not names:
        raise ValueError(f"{origin}: {folder} holds no *.json files (an OpenPose output folder "
                         "was expected)")
    base = os.path.basename(os.path.normpath(folder)) or "frames"
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w", format=tarfile.USTAR_FORMAT) as tar:
        for name in names:
            tar.add(os.path.join(folder, name), arcname=f"{base}/{name}", recursive=False)
    return buf.getvalue()


def keypoint_file(value: Any, pb2: Any, *, origin: str = "clip", fps: float = 0.0,
                  person: int = 0, width: int = 0, height: int = 0) -> Any:
    """A transmomo.v1.KeypointFile (of the stubs ``pb2``) holding ``value``:

    * a list of POSE_KEYPOINT frame dicts, one frame dict, or our JSON clip as a dict: sent as
      JSON (NumPy numbers become plain ones);
    * ``bytes``: a file's content, as it is;
    * a path (str or os.PathLike): a file's bytes, or a folder (an OpenPose output folder) as a
      tar archive of its ``*.json`` files.

    ``fps`` (0 = 30), ``width`` and ``height`` (0 = guessed) for formats that record none;
    ``person``: which detected person to follow (0 = the main one). The file's name in the
    server's errors is the path, else ``origin``. ValueError naming ``origin`` for a path that
    is not there or cannot be read, a folder without frame files, an empty list, or a value of
    another type; what is wrong inside a file the server says (TransmomoError,
    INVALID_ARGUMENT).
    """
    name = origin
    if isinstance(value, (bytes, bytearray, memoryview)):
        content = bytes(value)
    elif isinstance(value, (str, os.PathLike)):
        path = os.fspath(value)
        name = path
        if os.path.isdir(path):
            content = _folder_as_tar(path, origin)
        else:
            try:
                with open(path, "rb") as fh:
                    content = fh.read()
            except OSError as e:
                raise ValueError(f"{origin}: {path}: {e.strerror or e}") from None
    elif isinstance(value, (list, tuple, dict)):
        if not value:
            raise ValueError(f"{origin}: an empty {type(value).__name__} (POSE_KEYPOINT frames "
                             "were expected)")
        content = json.dumps(value, default=_json_value).encode()
    else:
        raise ValueError(f"{origin}: {type(value).__name__} is not an accepted input (POSE_KEYPOINT "
                         "frames, our JSON clip dict, a file's bytes, or a path of a keypoint "
                         "file or folder)")
    return pb2.KeypointFile(content=content, name=name, fps=float(fps), person=int(person),
                            width=int(width), height=int(height))


def pose_keypoint_frames(seq: Any, *, normalized: bool, width: Optional[int] = None,
                         height: Optional[int] = None) -> List[dict]:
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


def scene_pose_keypoint_frames(reply: Any, *, normalized: bool) -> List[dict]:
    """POSE_KEYPOINT frames of a transmomo.v1.RetargetSceneResponse: one per scene frame, with
    every retargeted person the frame holds (in track order; each written as
    pose_keypoint_frames writes one), canvas = the scene's frame."""
    frames = [{"people": [], "canvas_width": reply.width, "canvas_height": reply.height}
              for _ in range(reply.frames)]
    for person in reply.people:
        seq = person.whole_body if person.whole_body.frames > 0 else person.joints2d
        for i, frame in enumerate(pose_keypoint_frames(seq, normalized=normalized)):
            f = person.first_frame + i
            if 0 <= f < len(frames):
                frames[f]["people"].extend(frame["people"])
    return frames
