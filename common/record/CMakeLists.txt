# libswarm_record: the recording of a run (docs/RECORDING.md): RecordFrame -> messages
# (encode.*), the MCAP writer and reader, McapRecorder (with its writer thread). No transport.
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # its crc32 (Debian zlib1g-dev)

# Foxglove's published .proto files (proto/README.md), compiled by protoc into the build tree
# as foxglove/<Name>.pb.{h,cc} with the descriptor names "foxglove/<Name>.proto" (the import
# paths); google/protobuf/timestamp.proto is libprotobuf's own.
set(foxglove_protos Grid PackedElementField Pose Vector2 Vector3 Quaternion)
set(proto_out ${CMAKE_CURRENT_BINARY_DIR}/proto)
set(proto_srcs)
foreach(name IN LISTS foxglove_protos)
  add_custom_command(
    OUTPUT ${proto_out}/foxglove/${name}.pb.cc ${proto_out}/foxglove/${name}.pb.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${proto_out}
    COMMAND protobuf::protoc -I ${CMAKE_CURRENT_SOURCE_DIR}/proto --cpp_out=${proto_out} foxglove/${name}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/foxglove/${name}.proto protobuf::protoc
    COMMENT "protoc foxglove/${name}.proto" VERBATIM)
  list(APPEND proto_srcs ${proto_out}/foxglove/${name}.pb.cc)
endforeach()
add_library(swarm_record_proto STATIC ${proto_srcs})
target_include_directories(swarm_record_proto PUBLIC ${proto_out})
target_link_libraries(swarm_record_proto PUBLIC protobuf::libprotobuf)
target_compile_options(swarm_record_proto PRIVATE -w)  # protoc's code, not ours

add_library(swarm_record encode.cpp mcap_writer.cpp mcap_reader.cpp mcap_recorder.cpp)
add_library(swarm::record ALIAS swarm_record)
target_include_directories(swarm_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_record PUBLIC swarm::core Threads::Threads
  PRIVATE swarm_record_proto ZLIB::ZLIB zstd::libzstd_shared fmt::fmt nlohmann_json::nlohmann_json)
