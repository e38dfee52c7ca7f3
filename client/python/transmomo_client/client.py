"""The gRPC client of the transmomo service (transmomo.v1.Retargeter)."""

import os
from typing import Any, List, Optional, Tuple, Union

import grpc

from . import poses
from .stubs import load_stubs

_METHODS = {None: 0, "auto": 0, "decoder": 1, "lifted": 2, "lifted_limbs": 2, "lifted3d": 3,
            "lifted_3d": 3}
_VIEWS = {None: 0, "target": 1, "source": 2, "yaw": 3}
# Smoothing: None/"auto" leaves it to the server (robust, or Gaussian with a smoothing_sigma).
_SMOOTHINGS = {None: 0, "auto": 0, "robust": 1, "off": 2, "gaussian": 3}
_OUTPUTS = ("pose_keypoint", "png")
_OPENPOSE = 3  # LabelFormat.LABEL_FORMAT_OPENPOSE


class TransmomoError(Exception):
    """A call the server answered with an error: ``code`` (a grpc.StatusCode, e.g.
    grpc.StatusCode.INVALID_ARGUMENT), ``details`` (the server's message, which names the
    offending field; docs/api.md lists the codes) and ``rpc`` (the method's name)."""

    def __init__(self, rpc, code, details):
        self.rpc = rpc
        self.code = code
        self.details = details
        name = code.name if isinstance(code, grpc.StatusCode) else str(code)
        super().__init__(f"{rpc} failed: {name}: {details}")


def _read_pem(path, what):
    if path is None:
        return None
    try:
        with open(path, "rb") as fh:
            return fh.read()
    except OSError as e:
        raise ValueError(f"{what} {path}: cannot read: {e.strerror}") from None


def _frames_hint(value):
    """The frames of a POSE_KEYPOINT list (for a render's deadline); 0 for other inputs."""
    return len(value) if isinstance(value, (list, tuple)) else 0


def _enum(value, table, what):
    if isinstance(value, int) and not isinstance(value, bool):
        return value
    key = value.lower() if isinstance(value, str) else value
    if key not in table:
        raise ValueError(f"{what}: unknown value {value!r}; use one of "
                         f"{', '.join(k for k in table if k)}")
    return table[key]


class Client:
    """A connection to a transmomo server, reused by every call made through it.

    server: "HOST:PORT" (or any gRPC target, e.g. "dns:///NAME:PORT"). api_key: sent as
    "authorization: Bearer KEY" (default $TRANSMOMO_API_KEY; none for a server started with
    --insecure-no-auth). TLS: tls_ca, a PEM file of the CAs that sign the server's certificate
    (connects with TLS; else plaintext), tls_cert and tls_key, the client's PEM certificate chain
    and key for a server that asks for one (mTLS), tls_server_name, the name the server's
    certificate carries when it is not the host of ``server``. timeout: deadline of every call,
    seconds (a render of a POSE_KEYPOINT list gets 0.1 s more per frame).

    Every call raises TransmomoError (``.code`` a grpc.StatusCode, ``.details`` the server's
    message) when the server refuses it or cannot be reached.
    """

    def __init__(self, server: str = "localhost:50051", *, api_key: Optional[str] = None,
                 tls_ca: Optional[str] = None, tls_cert: Optional[str] = None,
                 tls_key: Optional[str] = None, tls_server_name: Optional[str] = None,
                 timeout: float = 120.0):
        self.pb2, pb2_grpc = load_stubs()
        self.server = server
        self.timeout = timeout
        key = api_key if api_key is not None else os.environ.get("TRANSMOMO_API_KEY")
        key = key.strip() if key else key
        self._metadata = (("authorization", f"Bearer {key}"),) if key else ()
        options = [("grpc.max_receive_message_length", -1),
                   ("grpc.max_send_message_length", -1)]
        if (tls_cert is None) != (tls_key is None):
            raise ValueError("tls_cert and tls_key go together (the client's certificate and "
                             "its private key)")
        if tls_server_name and not (tls_ca or tls_cert):
            raise ValueError("tls_server_name needs TLS (tls_ca, or tls_cert and tls_key)")
        if tls_ca or tls_cert:
            creds = grpc.ssl_channel_credentials(
                root_certificates=_read_pem(tls_ca, "tls_ca"),
                private_key=_read_pem(tls_key, "tls_key"),
                certificate_chain=_read_pem(tls_cert, "tls_cert"))
            if tls_server_name:
                options.append(("grpc.ssl_target_name_override", tls_server_name))
            self._channel = grpc.secure_channel(server, creds, options=options)
        else:
            self._channel = grpc.insecure_channel(server, options=options)
        self._stub = pb2_grpc.RetargeterStub(self._channel)

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- health ------------------------------------------------------------------------------

    def health(self, timeout: float = 2.0) -> bool:
        """True when the server's standard health service (grpc.health.v1.Health/Check, no key
        needed) answers SERVING; False when it cannot be reached or answers otherwise."""
        check = self._channel.unary_unary("/grpc.health.v1.Health/Check")
        try:
            # An empty HealthCheckRequest; the response is field 1, status (SERVING = 1).
            reply = check(b"", timeout=timeout)
        except grpc.RpcError:
            return False
        return reply == b"\x08\x01"

    # ---- calls -------------------------------------------------------------------------------

    def _call(self, name, request, timeout=None):
        try:
            return getattr(self._stub, name)(request, timeout=timeout or self.timeout,
                                             metadata=self._metadata)
        except grpc.RpcError as e:
            raise TransmomoError(name, e.code(), e.details()) from None

    # The raw RPCs of transmomo.v1.Retargeter (proto/transmomo/v1/retargeter.proto): a request
    # message of self.pb2 in, the response message out.

    def encode(self, request: Any, timeout: Optional[float] = None) -> Any:
        """Encode: the EncodeResponse (motion, body and view codes) of an EncodeRequest."""
        return self._call("Encode", request, timeout)

    def decode(self, request: Any, timeout: Optional[float] = None) -> Any:
        """Decode: the DecodeResponse (2D and 3D poses) of a DecodeRequest."""
        return self._call("Decode", request, timeout)

    def get_actor(self, actor_id: str, timeout: Optional[float] = None) -> Any:
        """GetActor: the GetActorResponse (the stored profile) of ``actor_id``."""
        return self._call("GetActor", self.pb2.GetActorRequest(actor_id=actor_id), timeout)

    def list_actors(self, page_size: int = 0, timeout: Optional[float] = None) -> List[Any]:
        """ListActors, every page: the stored ActorProfile messages, ordered by actor_id."""
        actors, token = [], ""
        while True:
            reply = self._call("ListActors", self.pb2.ListActorsRequest(
                page_size=page_size, page_token=token), timeout)
            actors.extend(reply.actors)
            token = reply.next_page_token
            if not token:
                return actors

    def delete_actor(self, actor_id: str, timeout: Optional[float] = None) -> Any:
        """DeleteActor: removes the stored actor (NOT_FOUND when there is none)."""
        return self._call("DeleteActor", self.pb2.DeleteActorRequest(actor_id=actor_id),
                          timeout)

    def file(self, value: Any, origin: str = "clip", fps: float = 0.0, person: int = 0) -> Any:
        """poses.keypoint_file with this client's stubs: any input as a KeypointFile."""
        return poses.keypoint_file(value, self.pb2, origin=origin, fps=fps, person=person)

    def retarget_request(self, dance: Any, still: Any = None, *, actor_id: Optional[str] = None,
                         method: Optional[str] = None, view: Optional[str] = None,
                         yaw: float = 0.0, smoothing: Optional[str] = None,
                         smoothing_sigma: float = 0.0, fps: float = 0.0,
                         person: int = 0) -> Any:
        """The RetargetRequest of ``dance`` onto ``still`` (any input of poses.keypoint_file; all
        its frames are the target) or onto the stored actor ``actor_id``, both sent as files
        that the server reads."""
        if (still is None) == (actor_id is None):
            raise ValueError("give exactly one target: still= or actor_id=")
        req = self.pb2.RetargetRequest(
            source_file=self.file(dance, "dance", fps=fps, person=person),
            view=_enum(view, _VIEWS, "view"), yaw=yaw,
            smoothing=_enum(smoothing, _SMOOTHINGS, "smoothing"), smoothing_sigma=smoothing_sigma,
            method=_enum(method, _METHODS, "method"))
        if actor_id is not None:
            req.actor_id = actor_id
        else:
            req.target_file.CopyFrom(self.file(still, "still", fps=fps, person=person))
        return req

    def retarget(self, request: Any, timeout: Optional[float] = None) -> Any:
        """Retarget: the RetargetResponse of a RetargetRequest (TransmomoError on failure)."""
        return self._call("Retarget", request, timeout)

    def render(self, request: Any, timeout: Optional[float] = None) -> List[Any]:
        """RenderView: the list of RenderViewResponse messages of a RenderViewRequest, in
        frame order (TransmomoError on failure)."""
        frames = []
        try:
            for reply in self._stub.RenderView(request, timeout=timeout or self.timeout,
                                               metadata=self._metadata):
                frames.append(reply)
        except grpc.RpcError as e:
            raise TransmomoError("RenderView", e.code(), e.details()) from None
        frames.sort(key=lambda r: r.frame_index)
        return frames

    def render_openpose(self, poses_in: Any, *, width: Optional[int] = None,
                        height: Optional[int] = None, fps: float = 0.0,
                        timeout: Optional[float] = None) -> List[bytes]:
        """OpenPose-style skeleton frames of poses as they are (RenderView of the sequence with
        LABEL_FORMAT_OPENPOSE, no cleaning beyond filling gaps): one PNG file (bytes) per
        frame, black canvas, body, hands and face in OpenPose's colours, as controlnet_aux
        draws them. poses_in: any input of poses.keypoint_file (POSE_KEYPOINT frames, e.g. a
        retarget_onto_still result); width x height in pixels (default the poses' canvas)."""
        for name, v in (("width", width), ("height", height)):
            if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < 1):
                raise ValueError(f"{name}: {v!r}; a positive whole number of pixels or None")
        request = self.pb2.RenderViewRequest(
            sequence_file=self.file(poses_in, "poses", fps=fps), width=width or 0,
            height=height or 0, format=_OPENPOSE, smoothing=_SMOOTHINGS["off"])
        t = timeout or self.timeout
        return [r.png for r in self.render(request, timeout=t + 0.1 * _frames_hint(poses_in))]

    def create_actor(self, actor_id: str, still: Any, *, overwrite: bool = False,
                     smoothing: Optional[str] = None, smoothing_sigma: float = 0.0,
                     fps: float = 0.0) -> Any:
        """CreateActor from any input of poses.keypoint_file; returns the CreateActorResponse."""
        return self._call("CreateActor", self.pb2.CreateActorRequest(
            actor_id=actor_id, sequence_file=self.file(still, "still", fps=fps),
            overwrite=overwrite,
            smoothing=_enum(smoothing, _SMOOTHINGS, "smoothing"),
            smoothing_sigma=smoothing_sigma))

    def retarget_onto_still(self, dance: Any, still: Any = None, *,
                            output: str = "pose_keypoint", width: Optional[int] = None,
                            height: Optional[int] = None, method: Optional[str] = None,
                            view: Optional[str] = None, yaw: float = 0.0,
                            smoothing: Optional[str] = None, smoothing_sigma: float = 0.0,
                            fps: float = 0.0, person: int = 0,
                            actor_id: Optional[str] = None, normalized: Optional[bool] = None,
                            timeout: Optional[float] = None) -> Union[List[dict], List[bytes]]:
        """The dance's motion on the still's body, in the still's frame; see
        transmomo_client.retarget_onto_still (this client's server and key)."""
        if output not in _OUTPUTS:
            raise ValueError(f"output: {output!r}; use \"pose_keypoint\" or \"png\"")
        for name, v in (("width", width), ("height", height)):
            if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < 1):
                raise ValueError(f"{name}: {v!r}; a positive whole number of pixels or None")
        req = self.retarget_request(dance, still, actor_id=actor_id, method=method, view=view,
                                    yaw=yaw, smoothing=smoothing,
                                    smoothing_sigma=smoothing_sigma, fps=fps, person=person)
        if output == "png":
            render = self.pb2.RenderViewRequest(retarget=req, width=width or 0,
                                                height=height or 0, format=_OPENPOSE)
            t = timeout or self.timeout
            replies = self.render(render, timeout=t + 0.1 * _frames_hint(dance))
            return [r.png for r in replies]
        reply = self.retarget(req, timeout)
        seq = reply.whole_body if reply.whole_body.frames > 0 else reply.joints2d
        if normalized is None:
            normalized = reply.source_normalized
        return poses.pose_keypoint_frames(seq, normalized=normalized, width=width,
                                          height=height)


    def _scene_target(self, value: Any, what: str) -> Any:
        if isinstance(value, Actor):
            return self.pb2.SceneTarget(actor_id=value.actor_id)
        return self.pb2.SceneTarget(target_file=self.file(value, what))

    def retarget_scene_request(self, scene: Any, targets: Any, *, method: Optional[str] = None,
                               smoothing: Optional[str] = None, smoothing_sigma: float = 0.0,
                               fps: float = 0.0) -> Any:
        """The RetargetSceneRequest of every person of ``scene`` (any input of
        poses.keypoint_file with several people) onto ``targets``: one target (any input of
        poses.keypoint_file but a list, or Actor("id")) for everyone; a list of them, one per
        person in track order (a list of one is one for everyone, so a target that is a list of
        POSE_KEYPOINT frames goes in a list of its own: [frames]); or a dict {track: target}
        (whole-number keys) for only the named people."""
        req = self.pb2.RetargetSceneRequest(
            source_file=self.file(scene, "scene", fps=fps),
            method=_enum(method, _METHODS, "method"),
            smoothing=_enum(smoothing, _SMOOTHINGS, "smoothing"),
            smoothing_sigma=smoothing_sigma)
        if isinstance(targets, dict) and not targets:
            raise ValueError("targets: an empty dict; name at least one track")
        if isinstance(targets, dict) and all(isinstance(k, int) for k in targets):
            # {track: target} (a dict with other keys is one target: a frame or our JSON clip)
            for track, target in sorted(targets.items()):
                if not isinstance(track, int) or isinstance(track, bool) or track < 0:
                    raise ValueError(f"targets: track {track!r}; tracks are numbers 0, 1, ...")
                t = self._scene_target(target, f"target of track {track}")
                t.tracks.append(track)
                req.targets.append(t)
        elif isinstance(targets, (list, tuple)):
            if not targets:
                raise ValueError("targets: an empty list; give one target per person")
            for k, target in enumerate(targets):
                req.targets.append(self._scene_target(target, f"target {k}"))
        else:
            req.targets.append(self._scene_target(targets, "target"))
        return req

    def retarget_scene(self, request: Any, timeout: Optional[float] = None) -> Any:
        """RetargetScene: the RetargetSceneResponse of a RetargetSceneRequest (TransmomoError
        on failure)."""
        return self._call("RetargetScene", request, timeout)

    def retarget_group(self, scene: Any, targets: Any, *, method: Optional[str] = None,
                       smoothing: Optional[str] = None, smoothing_sigma: float = 0.0,
                       fps: float = 0.0, normalized: Optional[bool] = None,
                       timeout: Optional[float] = None) -> List[dict]:
        """Every person of a group clip, each onto their own body, in the scene's frame; see
        transmomo_client.retarget_group (this client's server and key)."""
        reply = self.retarget_scene(
            self.retarget_scene_request(scene, targets, method=method, smoothing=smoothing,
                                        smoothing_sigma=smoothing_sigma, fps=fps), timeout)
        if normalized is None:
            normalized = reply.source_normalized
        return poses.scene_pose_keypoint_frames(reply, normalized=normalized)


class Actor:
    """A target stored on the server (CreateActor), for retarget_group's targets."""

    def __init__(self, actor_id: str):
        if not isinstance(actor_id, str) or not actor_id:
            raise ValueError(f"Actor: {actor_id!r}; an actor id is a non-empty string")
        self.actor_id = actor_id

    def __repr__(self) -> str:
        return f"Actor({self.actor_id!r})"


def retarget_onto_still(dance: Any, still: Any = None, *, server: str = "localhost:50051",
                        api_key: Optional[str] = None, output: str = "pose_keypoint",
                        width: Optional[int] = None, height: Optional[int] = None,
                        method: Optional[str] = None, view: Optional[str] = None,
                        yaw: float = 0.0, smoothing: Optional[str] = None,
                        smoothing_sigma: float = 0.0, fps: float = 0.0, person: int = 0,
                        actor_id: Optional[str] = None, normalized: Optional[bool] = None,
                        tls_ca: Optional[str] = None,
                        timeout: float = 120.0) -> Union[List[dict], List[bytes]]:
    """Retargets a dance onto the body in a still: the dance's motion, the still's body
    proportions, placed in the still's frame (its size, scale and first-frame hip position).

    dance: POSE_KEYPOINT frames (a list of ComfyUI / controlnet_aux frame dicts), our
        "transmomo.keypoints/1" clip (a dict), a file's bytes, or a path of any keypoint file or
        folder (POSE_KEYPOINT, our JSON, OpenPose JSON frames and folders, COCO results,
        COCO-WholeBody, MediaPipe, .npy): sent as a file that the server reads and tracks
        (poses.keypoint_file). Hands and face travel with the body when the dance has them.
    still: the target, the same kinds of input: one frame (a single POSE_KEYPOINT frame dict,
        a one-frame list, one OpenPose frame file, ...). Several frames are allowed and are all
        used as the target (the body is measured over them; the first frame places it).
        Instead of a still, ``actor_id`` names an actor stored on the server (CreateActor).
    output: "pose_keypoint": a list of POSE_KEYPOINT frame dicts, one per dance frame, one
        person each, canvas = the still's frame (or width x height): the body as COCO-18, the
        hands (21 points) and face (70 points) where the dance has them, present points
        (x, y, 1.0) and missing ones (0, 0, 0) as the DWPose node writes them; coordinates
        normalized to [0, 1] when the dance was normalized (``normalized`` overrides), else
        pixels. "png": a list of PNG files (bytes), one per dance frame, OpenPose-style
        skeleton frames as controlnet_aux draws them (black canvas; RenderView with
        LABEL_FORMAT_OPENPOSE), width x height (default the still's frame).
    method: None/"auto" (the server's best for the view), "lifted3d", "decoder" or "lifted";
        view: None (the target's), "target", "source" or "yaw" (with ``yaw``, radians).
    smoothing: how the server cleans both inputs: None/"auto" (its robust front end: swaps
        undone, outliers dropped, gaps filled, each joint smoothed as much as its shake calls
        for; or a Gaussian when ``smoothing_sigma`` > 0), "robust", "off" (the points as
        detected) or "gaussian" (the repairs, then a Gaussian of ``smoothing_sigma`` frames).
    fps: the frame rate of inputs that have none (POSE_KEYPOINT, OpenPose; 0 = 30). person:
        which person to follow in inputs with several (0 = the main one).
    server, api_key (default $TRANSMOMO_API_KEY), tls_ca, timeout (seconds): see Client.

    Raises ValueError for an option or an input that is no keypoint input at all (a path that
    is not there, a number; before any call), and TransmomoError (``.code`` a grpc.StatusCode,
    ``.details`` the server's message) when the server refuses the call, e.g. INVALID_ARGUMENT
    "source_file: dance: frame 3: people[0].pose_keypoints_2d ..." or "source: joint RWrist is
    missing in every frame", NOT_FOUND for an unknown actor, UNAVAILABLE when no server
    answers.
    """
    with Client(server, api_key=api_key, tls_ca=tls_ca, timeout=timeout) as client:
        return client.retarget_onto_still(
            dance, still, output=output, width=width, height=height, method=method, view=view,
            yaw=yaw, smoothing=smoothing, smoothing_sigma=smoothing_sigma, fps=fps,
            person=person, actor_id=actor_id, normalized=normalized)


def retarget_group(scene: Any, targets: Any, *, server: str = "localhost:50051",
                   api_key: Optional[str] = None, method: Optional[str] = None,
                   smoothing: Optional[str] = None, smoothing_sigma: float = 0.0,
                   fps: float = 0.0, normalized: Optional[bool] = None,
                   tls_ca: Optional[str] = None, timeout: float = 120.0) -> List[dict]:
    """Retargets every person of a group clip (a duet, a group dance), each onto their own body,
    in one call: each stays where they stood, at their size (people further back stay smaller
    and higher), in their own view, in the scene's frame (RetargetScene, docs/api.md).

    scene: any input of retarget_onto_still's ``dance`` with several people (POSE_KEYPOINT
        frames, OpenPose frames or folders, COCO or COCO-WholeBody results, ...); the server
        tracks everyone (``transmomo people`` lists the tracks).
    targets: one target for everyone (any input of retarget_onto_still's ``still`` but a list,
        or Actor("id") for a stored actor); a list of targets, one per person in track order (a
        list of one target is one for everyone: put a target that is a list of POSE_KEYPOINT
        frames in a list of its own); or a dict {track: target} (whole-number keys) to
        retarget only the named people.
    Returns POSE_KEYPOINT frames, one per scene frame, with every retargeted person the frame
    holds (in track order; as retarget_onto_still writes one), canvas = the scene's frame,
    normalized when the scene was (``normalized`` overrides).
    method, smoothing, smoothing_sigma, fps, server, api_key, tls_ca, timeout: as
    retarget_onto_still's.

    Raises ValueError for an option or input that is not one, and TransmomoError for what the
    server refuses, e.g. INVALID_ARGUMENT "targets: 3 targets for 2 people (tracks 0-1); ..."
    or "targets[0].tracks[0]: track 5 does not exist; ...".
    """
    with Client(server, api_key=api_key, tls_ca=tls_ca, timeout=timeout) as client:
        return client.retarget_group(scene, targets, method=method, smoothing=smoothing,
                                     smoothing_sigma=smoothing_sigma, fps=fps,
                                     normalized=normalized)
