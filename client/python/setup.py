"""Builds the transmomo-client wheel (pyproject.toml): transmomo_client plus the gRPC stubs of
proto/transmomo/v1/retargeter.proto, generated here as the package ``transmomo.v1``
(retargeter_pb2, retargeter_pb2_grpc) so that nothing is generated when the package is imported.

protoc with gRPC's Python plugin runs when the wheel is built: $PROTOC, else protoc on PATH, and
$GRPC_PYTHON_PLUGIN, else grpc_python_plugin on PATH (Debian: protobuf-compiler,
protobuf-compiler-grpc). The proto comes from $TRANSMOMO_PROTO_DIR, else the repository's proto/
(two folders up).
"""

import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO_FILE = os.path.join("transmomo", "v1", "retargeter.proto")


def _tool(env, name):
    path = os.environ.get(env) or shutil.which(name)
    if not path:
        raise SystemExit(f"transmomo-client: {name} not found (set {env}, or on Debian: "
                         "apt-get install protobuf-compiler protobuf-compiler-grpc); it generates "
                         "the gRPC stubs the package ships")
    return path


def generate_stubs(out_dir):
    """protoc's Python and gRPC output for the API into out_dir/transmomo/v1, with the
    package files that make transmomo.v1 importable."""
    proto_dir = os.environ.get("TRANSMOMO_PROTO_DIR") or os.path.join(HERE, "..", "..", "proto")
    proto_dir = os.path.abspath(proto_dir)
    if not os.path.isfile(os.path.join(proto_dir, PROTO_FILE)):
        raise SystemExit(f"transmomo-client: {os.path.join(proto_dir, PROTO_FILE)}: no such "
                         "file; set TRANSMOMO_PROTO_DIR to the folder holding "
                         "transmomo/v1/retargeter.proto")
    cmd = [_tool("PROTOC", "protoc"), "-I", proto_dir, f"--python_out={out_dir}",
           f"--grpc_python_out={out_dir}",
           f"--plugin=protoc-gen-grpc_python={_tool('GRPC_PYTHON_PLUGIN', 'grpc_python_plugin')}",
           os.path.join(proto_dir, PROTO_FILE)]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit(f"transmomo-client: {' '.join(cmd)} failed: "
                         f"{(run.stderr or run.stdout).strip()}")
    for package in ("transmomo", os.path.join("transmomo", "v1")):
        init = os.path.join(out_dir, package, "__init__.py")
        if not os.path.exists(init):
            with open(init, "w") as fh:
                fh.write('"""Generated from proto/transmomo/v1/retargeter.proto."""\n')


class BuildPyWithStubs(build_py):
    """build_py, then the stubs into the build folder (so into the wheel)."""

    def run(self):
        super().run()
        generate_stubs(self.build_lib)

    def get_outputs(self, include_bytecode=1):
        outputs = super().get_outputs(include_bytecode)
        for name in ("__init__.py", os.path.join("v1", "__init__.py"),
                     os.path.join("v1", "retargeter_pb2.py"),
                     os.path.join("v1", "retargeter_pb2_grpc.py")):
            outputs.append(os.path.join(self.build_lib, "transmomo", name))
        return outputs


setup(cmdclass={"build_py": BuildPyWithStubs})
