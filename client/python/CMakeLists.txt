# The Python client (client/python/transmomo_client) and its test against a real server:
# ctest -R python_client. It needs Debian's python3-grpcio and python3-protobuf at
# /usr/bin/python3 (scripts/ci/install-deps.sh), and protoc with gRPC's Python plugin
# (protobuf-compiler, protobuf-compiler-grpc) to generate the stubs at test time; without them
# the test is not registered (the C++ build does not need any of it).
set(TRANSMOMO_CLIENT_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python with grpcio and protobuf for the Python client's test")
find_program(TRANSMOMO_PROTOC protoc)
find_program(TRANSMOMO_GRPC_PYTHON_PLUGIN grpc_python_plugin)

set(_skip "")
if(NOT EXISTS "${TRANSMOMO_CLIENT_PYTHON}")
  set(_skip "${TRANSMOMO_CLIENT_PYTHON} not found")
else()
  execute_process(COMMAND "${TRANSMOMO_CLIENT_PYTHON}" -c "import grpc, google.protobuf"
                  RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _rc EQUAL 0)
    set(_skip "${TRANSMOMO_CLIENT_PYTHON} cannot import grpc and google.protobuf (apt-get install python3-grpcio python3-protobuf)")
  elseif(NOT TRANSMOMO_PROTOC OR NOT TRANSMOMO_GRPC_PYTHON_PLUGIN)
    set(_skip "protoc or grpc_python_plugin not found (apt-get install protobuf-compiler protobuf-compiler-grpc)")
  endif()
endif()

if(_skip)
  message(STATUS "python_client test not registered: ${_skip}")
  return()
endif()

add_test(NAME python_client
         COMMAND "${TRANSMOMO_CLIENT_PYTHON}" -m unittest discover
                 -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
set_tests_properties(python_client PROPERTIES
  TIMEOUT 300
  ENVIRONMENT
    "TRANSMOMO_SERVER=$<TARGET_FILE:transmomo-server>;TRANSMOMO_CLI=$<TARGET_FILE:transmomo>;TRANSMOMO_ROOT=${PROJECT_SOURCE_DIR};TRANSMOMO_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;TRANSMOMO_DEFAULT_DATA=${PROJECT_SOURCE_DIR}/../shared/data;PROTOC=${TRANSMOMO_PROTOC};GRPC_PYTHON_PLUGIN=${TRANSMOMO_GRPC_PYTHON_PLUGIN};PYTHONDONTWRITEBYTECODE=1")
