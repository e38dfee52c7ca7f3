"""The gRPC stubs of the transmomo.v1 API (proto/transmomo/v1/retargeter.proto).

They ship in the package as ``transmomo.v1.retargeter_pb2`` and ``retargeter_pb2_grpc``,
generated when the wheel is built (client/python/setup.py); nothing is generated at import.
"""

from types import ModuleType
from typing import Tuple


def load_stubs() -> Tuple[ModuleType, ModuleType]:
    """(retargeter_pb2, retargeter_pb2_grpc) of the installed package.

    Raises ImportError saying how to build the package when the stubs are missing (the source
    folder client/python used without building it).
    """
    try:
        from transmomo.v1 import retargeter_pb2, retargeter_pb2_grpc
    except ImportError as e:
        raise ImportError(
            "the transmomo.v1 gRPC stubs are not installed: install the transmomo-client wheel "
            "(python3 -m pip wheel --no-deps --no-build-isolation -w dist client/python, then "
            "python3 -m pip install dist/transmomo_client-*.whl), which generates them; the "
            "source folder client/python alone does not have them") from e
    return retargeter_pb2, retargeter_pb2_grpc
