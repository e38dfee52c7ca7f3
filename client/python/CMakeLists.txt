# The Python client (client/python: the transmomo-client wheel) and the ComfyUI node pack
# (client/comfyui), tested as users install them: ctest -R python_client runs
# scripts/ci/python-wheel-test.sh, which builds the wheel offline, installs it into a clean
# folder and runs both test suites against a real server. It needs, at /usr/bin/python3,
# Debian's python3-grpcio, python3-protobuf, python3-pip, python3-setuptools, python3-wheel,
# and for the node pack python3-torch, python3-numpy and python3-pil; and protoc with gRPC's
# Python plugin (protobuf-compiler, protobuf-compiler-grpc) to generate the stubs when the wheel
# is built (scripts/ci/install-deps.sh installs them all). Without them the test is not
# registered (the C++ build does not need any of it).
set(TRANSMOMO_CLIENT_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python with grpcio and protobuf for the Python client's test")
find_program(TRANSMOMO_PROTOC protoc)
find_program(TRANSMOMO_GRPC_PYTHON_PLUGIN grpc_python_plugin)

set(_skip "")
if(NOT EXISTS "${TRANSMOMO_CLIENT_PYTHON}")
  set(_skip "${TRANSMOMO_CLIENT_PYTHON} not found")
else()
  execute_process(COMMAND "${TRANSMOMO_CLIENT_PYTHON}" -c
                    "import setuptools, wheel, pip, grpc, google.protobuf, torch, numpy, PIL"
                  RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _rc EQUAL 0)
    set(_skip "${TRANSMOMO_CLIENT_PYTHON} cannot import grpc, google.protobuf, pip, setuptools, wheel, torch, numpy and PIL (apt-get install python3-grpcio python3-protobuf python3-pip python3-setuptools python3-wheel python3-torch python3-numpy python3-pil)")
  elseif(NOT TRANSMOMO_PROTOC OR NOT TRANSMOMO_GRPC_PYTHON_PLUGIN)
    set(_skip "protoc or grpc_python_plugin not found (apt-get install protobuf-compiler protobuf-compiler-grpc)")
  endif()
endif()

if(_skip)
  message(STATUS "python_client test not registered: ${_skip}")
  return()
endif()

add_test(NAME python_client
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/ci/python-wheel-test.sh
                 ${CMAKE_BINARY_DIR}/python-client)
set_tests_properties(python_client PROPERTIES
  TIMEOUT 600
  ENVIRONMENT
    "TRANSMOMO_CLIENT_PYTHON=${TRANSMOMO_CLIENT_PYTHON};TRANSMOMO_SERVER=$<TARGET_FILE:transmomo-server>;TRANSMOMO_CLI=$<TARGET_FILE:transmomo>;TRANSMOMO_ROOT=${PROJECT_SOURCE_DIR};TRANSMOMO_DEFAULT_DATA=${PROJECT_SOURCE_DIR}/../shared/data;PROTOC=${TRANSMOMO_PROTOC};GRPC_PYTHON_PLUGIN=${TRANSMOMO_GRPC_PYTHON_PLUGIN}")
