"""Python client of the transmomo motion-retargeting service (gRPC, transmomo.v1).

The one call most users need::

    from transmomo_client import retarget_onto_still
    frames = retarget_onto_still(dance_pose_keypoint, still_pose_keypoint,
                                 server="localhost:50051")          # POSE_KEYPOINT frames
    pngs = retarget_onto_still(dance, still, output="png")          # OpenPose-style PNGs
    group = retarget_group(duet_pose_keypoint, [still_a, still_b])  # everyone, each onto a body

The gRPC stubs (transmomo.v1) come with the package, generated when the wheel was built.
"""

from .client import Actor, Client, TransmomoError, retarget_group, retarget_onto_still
from .poses import keypoint_file, pose_keypoint_frames, scene_pose_keypoint_frames
from .stubs import load_stubs

__all__ = ["Actor", "Client", "TransmomoError", "keypoint_file", "load_stubs",
           "pose_keypoint_frames", "retarget_group", "retarget_onto_still",
           "scene_pose_keypoint_frames"]
