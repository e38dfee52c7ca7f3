"""The node classes (ComfyUI's conventions: INPUT_TYPES, RETURN_TYPES, FUNCTION, CATEGORY).

POSE_KEYPOINT is controlnet_aux's type: a list of frames {"people": [...], "canvas_width",
"canvas_height"} (docs/formats.md). IMAGE is a tensor [B, H, W, 3], float32 in [0, 1].
TRANSMOMO_ACTOR is an actor id (a string) made by the Actor node.

Every error reaches the ComfyUI user as one message: what the server said (its status code and
message, which names the offending input), or where no server answered.
"""

import threading

try:
    import grpc
    import transmomo_client
    _IMPORT_ERROR = None
except ImportError as e:  # the nodes still load; each says what is missing when it runs
    grpc = transmomo_client = None
    _IMPORT_ERROR = e

from .images import png_batch_to_image

CATEGORY = "transmomo"
METHODS = ["auto", "lifted3d", "decoder", "lifted"]
VIEWS = ["target", "source"]
SMOOTHINGS = ["auto", "robust", "off", "gaussian"]
ACTOR = "TRANSMOMO_ACTOR"

_clients = {}  # (server, api key) -> transmomo_client.Client: one connection each
_clients_lock = threading.Lock()


class TransmomoNodeError(Exception):
    """What a node tells the ComfyUI user: the server's answer, or where it looked."""


def _client(server, api_key):
    if _IMPORT_ERROR is not None:
        raise TransmomoNodeError(
            f"transmomo: the transmomo_client package is not installed in ComfyUI's Python "
            f"({_IMPORT_ERROR}); install it: python -m pip install transmomo_client-*.whl "
            "grpcio protobuf (the wheel is built from client/python)")
    server = server.strip()
    if not server:
        raise TransmomoNodeError("transmomo: the server input is empty; give HOST:PORT of a "
                                 "running transmomo-server")
    key = (server, api_key or None)
    with _clients_lock:
        if key not in _clients:
            _clients[key] = transmomo_client.Client(server, api_key=api_key or None)
        return _clients[key]


def _call(server, what, fn):
    """fn()'s result; its failures as one TransmomoNodeError the user can act on."""
    try:
        return fn()
    except transmomo_client.TransmomoError as e:
        if e.code == grpc.StatusCode.UNAVAILABLE:
            raise TransmomoNodeError(
                f"transmomo: no server answered at {server} ({e.details}); start one "
                "(transmomo-server --listen HOST:PORT) or set the node's server input") from None
        raise TransmomoNodeError(f"transmomo: {what}: {e.code.name}: {e.details}") from None
    except ValueError as e:  # an input the client refused before any call
        raise TransmomoNodeError(f"transmomo: {what}: {e}") from None


def _server_inputs():
    return {"server": ("STRING", {"default": "localhost:50051"})}


def _optional_key():
    return {"api_key": ("STRING", {"default": ""})}


class RetargetPoseOntoReference:
    """A dance's POSE_KEYPOINT on the reference's body, in the reference's canvas."""

    @classmethod
    def INPUT_TYPES(cls):
        required = {
            "dance": ("POSE_KEYPOINT",),
            "method": (METHODS, {"default": "auto"}),
            "view": (VIEWS, {"default": "target"}),
            "smoothing": (SMOOTHINGS, {"default": "auto"}),
            "smoothing_sigma": ("FLOAT", {"default": 0.0, "min": 0.0, "max": 10.0,
                                          "step": 0.1}),
        }
        required.update(_server_inputs())
        optional = {"reference": ("POSE_KEYPOINT",), "actor": (ACTOR,)}
        optional.update(_optional_key())
        return {"required": required, "optional": optional}

    RETURN_TYPES = ("POSE_KEYPOINT",)
    RETURN_NAMES = ("pose_keypoint",)
    FUNCTION = "retarget"
    CATEGORY = CATEGORY

    def retarget(self, dance, method, view, smoothing, smoothing_sigma, server, reference=None,
                 actor=None, api_key=""):
        if (reference is None) == (actor is None):
            raise TransmomoNodeError("transmomo: connect exactly one of reference (the photo's "
                                     "POSE_KEYPOINT) and actor")
        client = _client(server, api_key)
        frames = _call(server, "retarget", lambda: client.retarget_onto_still(
            dance, reference, actor_id=actor, method=method, view=view, smoothing=smoothing,
            smoothing_sigma=smoothing_sigma))
        return (frames,)


class RenderOpenPoseFrames:
    """POSE_KEYPOINT as OpenPose-style skeleton frames, the IMAGE batch pose-guided video
    generators take (black canvas, OpenPose colours, hands and face)."""

    @classmethod
    def INPUT_TYPES(cls):
        required = {"pose_keypoint": ("POSE_KEYPOINT",),
                    "width": ("INT", {"default": 0, "min": 0, "max": 4096}),
                    "height": ("INT", {"default": 0, "min": 0, "max": 4096})}
        required.update(_server_inputs())
        return {"required": required, "optional": _optional_key()}

    RETURN_TYPES = ("IMAGE",)
    RETURN_NAMES = ("image",)
    FUNCTION = "render"
    CATEGORY = CATEGORY

    def render(self, pose_keypoint, width, height, server, api_key=""):
        client = _client(server, api_key)
        pngs = _call(server, "render", lambda: client.render_openpose(
            pose_keypoint, width=width or None, height=height or None))
        return (png_batch_to_image(pngs),)


class StoreActor:
    """A reference stored on the server once (CreateActor), reused by id by the retarget node."""

    @classmethod
    def INPUT_TYPES(cls):
        required = {"reference": ("POSE_KEYPOINT",),
                    "actor_id": ("STRING", {"default": "reference"}),
                    "overwrite": ("BOOLEAN", {"default": True}),
                    "smoothing": (SMOOTHINGS, {"default": "auto"})}
        required.update(_server_inputs())
        return {"required": required, "optional": _optional_key()}

    RETURN_TYPES = (ACTOR,)
    RETURN_NAMES = ("actor",)
    FUNCTION = "store"
    CATEGORY = CATEGORY

    def store(self, reference, actor_id, overwrite, smoothing, server, api_key=""):
        client = _client(server, api_key)
        reply = _call(server, "actor", lambda: client.create_actor(
            actor_id, reference, overwrite=overwrite, smoothing=smoothing))
        return (reply.profile.actor_id,)


NODE_CLASS_MAPPINGS = {
    "TransmomoRetargetPose": RetargetPoseOntoReference,
    "TransmomoRenderOpenPose": RenderOpenPoseFrames,
    "TransmomoStoreActor": StoreActor,
}
NODE_DISPLAY_NAME_MAPPINGS = {
    "TransmomoRetargetPose": "Retarget pose onto reference (transmomo)",
    "TransmomoRenderOpenPose": "Render OpenPose frames (transmomo)",
    "TransmomoStoreActor": "Store actor (transmomo)",
}
