"""transmomo's ComfyUI nodes: a dance's POSE_KEYPOINT retargeted onto the body of a reference
(one photo's POSE_KEYPOINT, or an actor stored on the server), OpenPose-style frames of
POSE_KEYPOINT as an IMAGE batch, and actors stored once and reused by id.

Install: copy or link this folder into ComfyUI/custom_nodes/, install the transmomo-client
wheel into ComfyUI's Python (python -m pip install transmomo_client-*.whl grpcio protobuf), and
start a transmomo-server; the nodes take its address (and API key) as inputs.
"""

from .nodes import NODE_CLASS_MAPPINGS, NODE_DISPLAY_NAME_MAPPINGS

__all__ = ["NODE_CLASS_MAPPINGS", "NODE_DISPLAY_NAME_MAPPINGS"]
