# common/: shared building blocks. Dependencies point down only:
# core <- metrics, config <- dds <- node. Only node-level code links vil_dds.

add_library(vil_core STATIC core/src/clock.cpp metrics/src/latency_histogram.cpp metrics/src/loop_timing.cpp)
target_include_directories(vil_core PUBLIC core/include metrics/include)
vil_target_defaults(vil_core)

add_library(vil_config STATIC config/src/config_reader.cpp)
target_include_directories(vil_config PUBLIC config/include)
target_link_libraries(vil_config PUBLIC vil_core yaml-cpp)
vil_target_defaults(vil_config)

add_library(vil_log STATIC log/src/log.cpp)
target_include_directories(vil_log PUBLIC log/include)
target_link_libraries(vil_log PUBLIC spdlog::spdlog)
vil_target_defaults(vil_log)

add_library(vil_dds STATIC dds/src/json_writer.cpp dds/src/topics.cpp dds/src/participant.cpp ${VIL_MSG_REFLECT_SOURCE})
add_dependencies(vil_dds vil_msg_reflect_gen)
set_source_files_properties(${VIL_MSG_REFLECT_SOURCE} PROPERTIES GENERATED TRUE)
target_include_directories(vil_dds PUBLIC dds/include)
target_link_libraries(vil_dds PUBLIC vil_core vil_msgs fastrtps)
vil_target_defaults(vil_dds)

add_library(vil_node STATIC node/src/node_runtime.cpp node/src/node_cli.cpp node/src/can_channel.cpp)
target_include_directories(vil_node PUBLIC node/include)
target_link_libraries(vil_node PUBLIC vil_dds vil_config vil_log vil_can CLI11::CLI11)
target_compile_definitions(vil_node PUBLIC VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
vil_target_defaults(vil_node)

add_library(vil_recording STATIC recording/src/recording.cpp)
target_include_directories(vil_recording PUBLIC recording/include)
target_link_libraries(vil_recording PUBLIC vil_core SQLite::SQLite3)
vil_target_defaults(vil_recording)

# CAN: bus frames, the table-driven signal packer, and the codec generated at
# build time from the one DBC of the vehicle interface.
set(VIL_DBC ${CMAKE_CURRENT_SOURCE_DIR}/can/vehicle.dbc)
set(VIL_DBC_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/can_gen)
add_custom_command(
  OUTPUT ${VIL_DBC_GEN_DIR}/vil_dbc.hpp ${VIL_DBC_GEN_DIR}/vil_dbc.cpp
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/can/codegen/dbc_codegen.py ${VIL_DBC} ${VIL_DBC_GEN_DIR}
  DEPENDS ${VIL_DBC} ${CMAKE_CURRENT_SOURCE_DIR}/can/codegen/dbc_codegen.py
  COMMENT "dbc_codegen: vehicle.dbc"
  VERBATIM)
add_library(vil_can STATIC can/src/signal_codec.cpp can/src/cannelloni.cpp can/src/can_bus.cpp ${VIL_DBC_GEN_DIR}/vil_dbc.cpp)
target_include_directories(vil_can PUBLIC can/include ${VIL_DBC_GEN_DIR})
target_compile_definitions(vil_can PUBLIC VIL_DBC_FILE="${VIL_DBC}")
target_link_libraries(vil_can PUBLIC vil_core)
vil_target_defaults(vil_can)
