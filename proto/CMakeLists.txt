# proto/: the wire API and the stored profile. transmomo_proto = transmomo/v1/retargeter.proto
# (messages + gRPC stubs), generated into the build dir. transmomo_health_proto = grpc-proto's
# standard health API, for clients only (the server uses libgrpc++'s built-in health service).
# grpc's reflection.proto is never compiled here: linking gRPC::grpc++_reflection provides it,
# and a second copy aborts at startup. transmomo_store_proto (below): the profile stores' value.
find_package(Protobuf REQUIRED GLOBAL)
find_package(gRPC CONFIG REQUIRED GLOBAL)

set(TRANSMOMO_PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${TRANSMOMO_PROTO_GEN_DIR})

# transmomo_generate_grpc(<proto dir> <relative .proto> <out var>): .pb/.grpc.pb sources.
function(transmomo_generate_grpc proto_dir rel out_var)
  string(REGEX REPLACE "\\.proto$" "" stem ${rel})
  set(gen ${TRANSMOMO_PROTO_GEN_DIR}/${stem})
  add_custom_command(
    OUTPUT ${gen}.pb.cc ${gen}.pb.h ${gen}.grpc.pb.cc ${gen}.grpc.pb.h
    COMMAND protobuf::protoc
    ARGS --proto_path=${proto_dir} --cpp_out=${TRANSMOMO_PROTO_GEN_DIR}
         --grpc_out=${TRANSMOMO_PROTO_GEN_DIR}
         --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
         ${proto_dir}/${rel}
    DEPENDS ${proto_dir}/${rel} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${rel}")
  set(${out_var} ${gen}.pb.cc ${gen}.grpc.pb.cc PARENT_SCOPE)
endfunction()

transmomo_generate_grpc(${CMAKE_CURRENT_SOURCE_DIR} transmomo/v1/retargeter.proto API_SRCS)
add_library(transmomo_proto STATIC ${API_SRCS})
target_include_directories(transmomo_proto SYSTEM PUBLIC ${TRANSMOMO_PROTO_GEN_DIR})
target_link_libraries(transmomo_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

transmomo_generate_grpc(/usr/share/grpc-proto grpc/health/v1/health.proto HEALTH_SRCS)
add_library(transmomo_health_proto STATIC ${HEALTH_SRCS})
target_include_directories(transmomo_health_proto SYSTEM PUBLIC ${TRANSMOMO_PROTO_GEN_DIR})
target_link_libraries(transmomo_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# transmomo_store_proto: the actor profile as the profile stores keep it (messages only, no
# gRPC): transmomo/store/v1/stored_profile.proto.
set(STORE_PROTO transmomo/store/v1/stored_profile.proto)
set(STORE_GEN ${TRANSMOMO_PROTO_GEN_DIR}/transmomo/store/v1/stored_profile)
add_custom_command(
  OUTPUT ${STORE_GEN}.pb.cc ${STORE_GEN}.pb.h
  COMMAND protobuf::protoc
  ARGS --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${TRANSMOMO_PROTO_GEN_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/${STORE_PROTO}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${STORE_PROTO} protobuf::protoc
  COMMENT "protoc ${STORE_PROTO}")
add_library(transmomo_store_proto STATIC ${STORE_GEN}.pb.cc)
target_include_directories(transmomo_store_proto SYSTEM PUBLIC ${TRANSMOMO_PROTO_GEN_DIR})
target_link_libraries(transmomo_store_proto PUBLIC protobuf::libprotobuf)

# transmomo_clip_wire: formats::KeypointClip <-> KeypointSequence (wire/keypoint_clip_wire.h),
# shared by the client and the server.
add_library(transmomo_clip_wire STATIC wire/keypoint_clip_wire.cc)
target_include_directories(transmomo_clip_wire PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_clip_wire PUBLIC transmomo_proto transmomo_formats)
target_compile_options(transmomo_clip_wire PRIVATE ${TRANSMOMO_WARNINGS})
