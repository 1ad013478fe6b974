# libswarm_record: the recording of a run (docs/RECORDING.md): RecordFrame -> messages
# (encode.*), the MCAP writer and reader, McapRecorder (with its writer thread). No transport.
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # its crc32 (Debian zlib1g-dev)
add_library(swarm_record encode.cpp mcap_writer.cpp mcap_reader.cpp mcap_recorder.cpp)
add_library(swarm::record ALIAS swarm_record)
target_include_directories(swarm_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_record PUBLIC swarm::core Threads::Threads PRIVATE ZLIB::ZLIB zstd::libzstd_shared fmt::fmt nlohmann_json::nlohmann_json)
