"""The gRPC stubs of proto/transmomo/v1/retargeter.proto, generated on demand.

No generated file is committed: ``generate_stubs`` runs protoc with gRPC's Python plugin
(Debian: packages protobuf-compiler and protobuf-compiler-grpc; or the ``grpcio-tools`` pip
package, used when it is importable and no protoc is found) into a folder, and ``load_stubs``
imports the result::

    protoc -I proto --python_out=OUT --grpc_python_out=OUT \\
        --plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin \\
        proto/transmomo/v1/retargeter.proto

which writes OUT/transmomo/v1/retargeter_pb2.py and retargeter_pb2_grpc.py (imported as
``transmomo.v1.retargeter_pb2``; OUT is put first on ``sys.path``).
"""

import atexit
import importlib
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile

PROTO_FILE = os.path.join("transmomo", "v1", "retargeter.proto")
_GENERATED = ("retargeter_pb2.py", "retargeter_pb2_grpc.py")

_loaded = None  # (pb2, pb2_grpc, folder) once imported: a process imports one copy


def default_proto_dir():
    """The folder holding transmomo/v1/retargeter.proto: $TRANSMOMO_PROTO_DIR, else the
    repository's proto/ (this package lives in client/python/transmomo_client/)."""
    env = os.environ.get("TRANSMOMO_PROTO_DIR")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "proto"))


def _find_plugin(plugin):
    if plugin:
        return plugin
    env = os.environ.get("GRPC_PYTHON_PLUGIN")
    if env:
        return env
    found = shutil.which("grpc_python_plugin")
    if found:
        return found
    return "/usr/bin/grpc_python_plugin"


def _up_to_date(out_dir, proto_path):
    target = os.path.join(out_dir, "transmomo", "v1")
    try:
        proto_time = os.path.getmtime(proto_path)
        return all(os.path.getmtime(os.path.join(target, f)) >= proto_time for f in _GENERATED)
    except OSError:
        return False


def generate_stubs(out_dir=None, *, proto_dir=None, protoc=None, plugin=None, force=False):
    """Generates the Python stubs of the transmomo.v1 API into ``out_dir`` and returns it.

    out_dir: the folder to write into (created if needed; an up-to-date copy there is kept
        unless ``force``); None = a new temporary folder removed when the process exits.
    proto_dir: the folder holding transmomo/v1/retargeter.proto (default: default_proto_dir()).
    protoc: the protoc executable (default: $PROTOC, else protoc on PATH, else grpcio-tools'
        grpc_tools.protoc when it is installed).
    plugin: gRPC's Python plugin (default: $GRPC_PYTHON_PLUGIN, else grpc_python_plugin on
        PATH, else /usr/bin/grpc_python_plugin); not needed with grpc_tools.

    Raises RuntimeError with protoc's message when generation fails.
    """
    proto_dir = os.path.abspath(proto_dir or default_proto_dir())
    proto_path = os.path.join(proto_dir, PROTO_FILE)
    if not os.path.isfile(proto_path):
        raise RuntimeError(
            f"{proto_path}: no such file; pass proto_dir= or set TRANSMOMO_PROTO_DIR to the "
            "folder holding transmomo/v1/retargeter.proto (the repository's proto/)")
    if out_dir is None:
        out_dir = tempfile.mkdtemp(prefix="transmomo-stubs-")
        atexit.register(shutil.rmtree, out_dir, True)
    out_dir = os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    if not force and _up_to_date(out_dir, proto_path):
        return out_dir

    # Generated into a fresh folder beside the final place, then moved in file by file, so
    # that another process sharing the cache never imports a half-written module.
    work = tempfile.mkdtemp(prefix=".gen-", dir=out_dir)
    try:
        protoc = protoc or os.environ.get("PROTOC") or shutil.which("protoc")
        if protoc:
            cmd = [protoc, "-I", proto_dir, f"--python_out={work}", f"--grpc_python_out={work}",
                   f"--plugin=protoc-gen-grpc_python={_find_plugin(plugin)}", proto_path]
        else:
            if importlib.util.find_spec("grpc_tools") is None:  # pip install grpcio-tools
                raise RuntimeError(
                    "no protoc found to generate the transmomo stubs: install protoc and gRPC's "
                    "Python plugin (Debian: apt-get install protobuf-compiler "
                    "protobuf-compiler-grpc) or pip install grpcio-tools, or pass protoc=")
            cmd = [sys.executable, "-m", "grpc_tools.protoc", "-I", proto_dir,
                   f"--python_out={work}", f"--grpc_python_out={work}", proto_path]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError(f"generating the stubs failed ({' '.join(cmd)}): "
                               f"{(run.stderr or run.stdout).strip()}")
        target = os.path.join(out_dir, "transmomo", "v1")
        os.makedirs(target, exist_ok=True)
        for pkg in (os.path.join(out_dir, "transmomo"), target):
            init = os.path.join(pkg, "__init__.py")
            if not os.path.exists(init):
                open(init, "w").close()
        for name in _GENERATED:
            os.replace(os.path.join(work, "transmomo", "v1", name), os.path.join(target, name))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return out_dir


def load_stubs(stubs_dir=None, **generate_options):
    """Returns (retargeter_pb2, retargeter_pb2_grpc), generating them first (generate_stubs
    into ``stubs_dir``; None = $TRANSMOMO_STUBS_DIR, else a temporary folder). A process
    imports the stubs once: later calls return the same modules."""
    global _loaded
    if _loaded is not None:
        return _loaded[0], _loaded[1]
    if stubs_dir is None:
        stubs_dir = os.environ.get("TRANSMOMO_STUBS_DIR") or None
    folder = generate_stubs(stubs_dir, **generate_options)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    importlib.invalidate_caches()
    pb2 = importlib.import_module("transmomo.v1.retargeter_pb2")
    pb2_grpc = importlib.import_module("transmomo.v1.retargeter_pb2_grpc")
    _loaded = (pb2, pb2_grpc, folder)
    return pb2, pb2_grpc
