add_library(vil_twin_core STATIC core/src/signal_plan.cpp core/src/signal_programme.cpp core/src/route_frame.cpp core/src/reference_line.cpp core/src/geodesy.cpp core/src/phev_powertrain.cpp
                                 core/src/scenario.cpp core/src/virtual_vehicle.cpp core/src/vehicle_can_link.cpp
                                 core/src/ego_insertion.cpp)
target_include_directories(vil_twin_core PUBLIC core/include)
target_link_libraries(vil_twin_core PUBLIC vil_core vil_config vil_can)
vil_target_defaults(vil_twin_core)

# The SUMO bridge: one source compiled against libsumo and against libtraci.
find_library(SUMO_LIBSUMO sumocpp REQUIRED)
find_library(SUMO_LIBTRACI tracicpp REQUIRED)
add_library(vil_sumo_bridge STATIC sumo/src/sumo_bridge.cpp sumo/src/sumo_world.cpp sumo/src/sumo_backend.cpp sumo/src/sumo_backend_traci.cpp)
set_source_files_properties(sumo/src/sumo_backend_traci.cpp PROPERTIES COMPILE_DEFINITIONS VIL_SUMO_LIBTRACI)
target_include_directories(vil_sumo_bridge PUBLIC sumo/include)
target_link_libraries(vil_sumo_bridge PUBLIC vil_twin_core PRIVATE ${SUMO_LIBSUMO} ${SUMO_LIBTRACI})
vil_target_defaults(vil_sumo_bridge)

add_executable(vil-twin node/src/main.cpp)
target_link_libraries(vil-twin PRIVATE vil_twin_core vil_sumo_bridge vil_node_can vil_artifacts)
target_compile_definitions(vil-twin PRIVATE VIL_SCENARIO_BUILD_DIR="${VIL_SCENARIO_BUILD_DIR}")
add_dependencies(vil-twin scenario_networks)
vil_target_defaults(vil-twin)

# DSRC: the roadside-unit stand-in and the SPaT adapter (pure cores; nodes below).
add_library(vil_spat_core STATIC spat/src/signal_plan_file.cpp spat/src/rsu.cpp spat/src/spat_ingest.cpp)
target_include_directories(vil_spat_core PUBLIC spat/include)
target_link_libraries(vil_spat_core PUBLIC vil_twin_core vil_j2735 vil_config)
vil_target_defaults(vil_spat_core)

# The DSRC stand-ins' UDP socket (also the drills' malformed-packet sender).
add_library(vil_spat_udp STATIC spat/node/udp_socket.cpp)
target_include_directories(vil_spat_udp PUBLIC spat/node)
target_link_libraries(vil_spat_udp PUBLIC vil_core)
vil_target_defaults(vil_spat_udp)

add_executable(vil-rsu spat/node/rsu_main.cpp)
target_link_libraries(vil-rsu PRIVATE vil_spat_core vil_spat_udp vil_node)
vil_target_defaults(vil-rsu)

add_executable(vil-spat-ingest spat/node/ingest_main.cpp)
target_link_libraries(vil-spat-ingest PRIVATE vil_spat_core vil_spat_udp vil_node)
vil_target_defaults(vil-spat-ingest)
