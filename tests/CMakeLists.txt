# Test tiers by ctest label: unit (pure cores, no middleware) and
# integration (real processes over real DDS). Later tiers: hardware, drill,
# mutation, fuzz, bench (bench is excluded from the default test command).
include(GoogleTest)

function(vil_unit_test name)
  add_executable(${name} unit/${name}.cpp)
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARGN})
  vil_target_defaults(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

vil_unit_test(test_latency_histogram vil_core)
vil_unit_test(test_loop_timing vil_core)
vil_unit_test(test_event_pacer vil_core)
vil_unit_test(test_late_input_retry vil_core)
vil_unit_test(test_lockstep_watermarks vil_lockstep)
vil_unit_test(test_lockstep_protocol vil_lockstep)
vil_unit_test(test_latest_value vil_core)
vil_unit_test(test_config_reader vil_config)
vil_unit_test(test_parameter_table vil_config)
vil_unit_test(test_signal_plan vil_twin_core)
vil_unit_test(test_signal_programme vil_twin_core)
vil_unit_test(test_route_frame vil_twin_core)
vil_unit_test(test_reference_line vil_twin_core)
vil_unit_test(test_scenario vil_twin_core)
vil_unit_test(test_geodesy vil_twin_core)
vil_unit_test(test_ego_insertion vil_twin_core)
vil_unit_test(test_vehicle_can_link vil_twin_core)
vil_unit_test(test_lateral_closed_loop vil_planner_core vil_actuator_control vil_twin_core)
vil_unit_test(test_powertrain_calibration vil_twin_core vil_planner_core)
vil_unit_test(test_fail_safe vil_actuator_config)
target_compile_definitions(test_fail_safe PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
vil_unit_test(test_e2e_check vil_safety)
vil_unit_test(test_actuator_controller vil_actuator_control vil_twin_core)
vil_unit_test(test_lane_selector vil_planner_core)
vil_unit_test(test_lane_keeping vil_planner_core)
vil_unit_test(test_energy_fit vil_planner_core)
vil_unit_test(test_tracking_mpc vil_planner_core)
vil_unit_test(test_road_profile vil_planner_core)
vil_unit_test(test_lane_change vil_planner_core)
vil_unit_test(test_planner_core vil_planner_core)
vil_unit_test(test_planner_snapshot vil_planner_io)
vil_unit_test(test_lane_change_requests vil_planner_core)
vil_unit_test(test_lane_planner vil_planner_core)
vil_unit_test(test_collision_guard vil_planner_core)
vil_unit_test(test_json_reflect vil_dds)
vil_unit_test(test_qos_profiles vil_dds)
vil_unit_test(test_topic_table vil_dds)
target_compile_definitions(test_qos_profiles PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
vil_unit_test(test_recording vil_recording)
vil_unit_test(test_run_artifacts vil_recording vil_dds vil_artifacts)
target_include_directories(test_run_artifacts PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_dbc_codec vil_can)
vil_unit_test(test_cannelloni vil_can)
vil_unit_test(test_can_fault_injector vil_can)

add_library(vil_test_process STATIC integration/process_helpers.cpp)
target_include_directories(vil_test_process PUBLIC integration)
target_compile_definitions(vil_test_process PUBLIC VIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                  VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
target_link_libraries(vil_test_process PUBLIC vil_recording vil_dds GTest::gtest)
vil_target_defaults(vil_test_process)

function(vil_integration_test name)
  add_executable(${name} integration/${name}.cpp)
  target_link_libraries(${name} PRIVATE GTest::gtest_main vil_test_process)
  add_dependencies(${name} vil vil-twin vil-planner vil-actuator vil-recorder vil-plan)
  vil_target_defaults(${name})
  # Extra arguments are further test properties (name value ...).
  gtest_discover_tests(${name} PROPERTIES LABELS integration TIMEOUT 300 ${ARGN} DISCOVERY_TIMEOUT 60)
endfunction()

vil_integration_test(test_lockstep_run)
target_link_libraries(test_lockstep_run PRIVATE vil_planner_io)
vil_integration_test(test_process_lifecycle)
vil_integration_test(test_energy_fit_cli)
vil_integration_test(test_closed_loop_can)
vil_integration_test(test_can_bus_udp)
target_link_libraries(test_can_bus_udp PRIVATE vil_can)
add_dependencies(test_energy_fit_cli vil-energy-fit)

# Real SUMO, no DDS: libsumo in the test process, libtraci to a sumo child.
add_executable(test_sumo_world integration/test_sumo_world.cpp)
target_link_libraries(test_sumo_world PRIVATE GTest::gtest_main vil_sumo_bridge vil_config vil_spat_core)
target_compile_definitions(test_sumo_world PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}"
                                                   VIL_SCENARIO_BUILD_DIR="${VIL_SCENARIO_BUILD_DIR}")
add_dependencies(test_sumo_world scenario_networks)
vil_target_defaults(test_sumo_world)
gtest_discover_tests(test_sumo_world PROPERTIES LABELS integration TIMEOUT 300 DISCOVERY_TIMEOUT 60)

# bench: prints figures, asserts nothing about time; excluded from the default test command.
find_package(benchmark REQUIRED)
add_executable(bench_planner bench/bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE vil_planner_core benchmark::benchmark)
vil_target_defaults(bench_planner)
add_test(NAME bench_planner COMMAND bench_planner)
set_tests_properties(bench_planner PROPERTIES LABELS bench)
add_executable(bench_time_split bench/bench_time_split.cpp)
target_link_libraries(bench_time_split PRIVATE benchmark::benchmark)
target_include_directories(bench_time_split PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
target_compile_definitions(bench_time_split PRIVATE VIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(bench_time_split vil vil-twin vil-planner vil-actuator vil-recorder)
vil_target_defaults(bench_time_split)
add_test(NAME bench_time_split COMMAND bench_time_split)
set_tests_properties(bench_time_split PROPERTIES LABELS bench)

# J2735 codec; reads the interoperability vectors from ../shared/vectors when that folder exists.
vil_unit_test(test_j2735 vil_j2735)
# The vectors live beside the repository (../shared/vectors) or where VIL_VECTORS_DIR says.
if(DEFINED ENV{VIL_VECTORS_DIR})
  set(VIL_VECTORS_DIR $ENV{VIL_VECTORS_DIR})
else()
  get_filename_component(VIL_VECTORS_DIR ${PROJECT_SOURCE_DIR}/../shared/vectors ABSOLUTE)
endif()
target_compile_definitions(test_j2735 PRIVATE VIL_VECTORS_DIR="${VIL_VECTORS_DIR}")
vil_unit_test(test_spat_ingest vil_spat_core)
vil_unit_test(test_realtime_settings vil_node)
add_test(NAME Layering.Python COMMAND /usr/bin/python3 -m unittest -v test_layering
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/unit)
set_tests_properties(Layering.Python PROPERTIES LABELS unit ENVIRONMENT "VIL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME LatencyReport.Python COMMAND /usr/bin/python3 -m unittest -v test_latency_report
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/unit)
set_tests_properties(LatencyReport.Python PROPERTIES LABELS unit ENVIRONMENT
                                                     "PYTHONPATH=${PROJECT_SOURCE_DIR}/deploy/tools")
vil_unit_test(test_run_metrics)
target_sources(test_run_metrics PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/run_metrics.cpp
                                        ${PROJECT_SOURCE_DIR}/deploy/vil/stop_causes.cpp)
vil_unit_test(test_stop_causes)
target_sources(test_stop_causes PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/stop_causes.cpp)
target_include_directories(test_stop_causes PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
target_include_directories(test_run_metrics PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_slurm_executor vil_node vil_artifacts)
target_sources(test_slurm_executor PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/slurm_executor.cpp
                                           ${PROJECT_SOURCE_DIR}/deploy/vil/supervisor.cpp
                                           ${PROJECT_SOURCE_DIR}/deploy/vil/domain_pick.cpp)
target_include_directories(test_slurm_executor PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_security_cost vil_artifacts fmt::fmt)
target_sources(test_security_cost PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/security_cost.cpp)
target_include_directories(test_security_cost PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_experiment_config vil_config vil_twin_core vil_planner_strategy)
target_sources(test_experiment_config PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/experiment_config.cpp)
target_include_directories(test_experiment_config PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
target_compile_definitions(test_experiment_config PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
vil_unit_test(test_supervisor vil_log)
target_sources(test_supervisor PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/supervisor.cpp)
target_include_directories(test_supervisor PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_domain_pick)
target_sources(test_domain_pick PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/domain_pick.cpp)
target_include_directories(test_domain_pick PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_cpu_slots)
target_sources(test_cpu_slots PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/cpu_slots.cpp)
target_include_directories(test_cpu_slots PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_unit_test(test_drill_verdict)
target_sources(test_drill_verdict PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/drill_verdict.cpp)
target_include_directories(test_drill_verdict PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
vil_integration_test(test_spat_actual)
vil_integration_test(test_experiment)
# Two runs at a time and a cluster beside them: not beside the real-time tests.
vil_integration_test(test_slurm_experiment TIMEOUT 1200 RUN_SERIAL TRUE)
target_compile_definitions(test_slurm_experiment PRIVATE VIL_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_experiment PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
target_sources(test_experiment PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/experiment_table.cpp)
target_include_directories(test_experiment PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
target_link_libraries(test_experiment PRIVATE vil_artifacts)
foreach(t test_operator test_transports test_task_threads)
  vil_integration_test(${t})
  target_include_directories(${t} PRIVATE support)
  target_link_libraries(${t} PRIVATE vil_node vil_twin_core)
endforeach()
add_dependencies(test_spat_actual vil-rsu vil-spat-ingest)
# Each process README's parameter table is what the process prints from its reader.
add_test(NAME ParameterTables.MatchWhatEachProcessPrints
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/deploy/tools/parameter_tables.py --bin-dir
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --check)
set_tests_properties(ParameterTables.MatchWhatEachProcessPrints PROPERTIES LABELS integration)
# It measures latency and jitter: alone, not beside another test's load.
vil_integration_test(test_latency RUN_SERIAL TRUE)
vil_integration_test(test_late_frames RUN_SERIAL TRUE)
vil_integration_test(test_reader_deadlines)
vil_integration_test(test_reader_latency)
target_link_libraries(test_reader_latency PRIVATE vil_node)
vil_integration_test(test_realtime_threads)
vil_integration_test(test_security)
target_link_libraries(test_security PRIVATE vil_artifacts)
add_dependencies(test_latency vil-dds-pingpong)
target_link_libraries(test_latency PRIVATE vil_artifacts yaml-cpp fmt::fmt)
target_sources(test_latency PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil/security_cost.cpp)
target_include_directories(test_latency PRIVATE ${PROJECT_SOURCE_DIR}/deploy/vil)
# Three network namespaces with fixed names: never two at a time.
add_executable(test_three_computers integration/test_three_computers.cpp)
target_link_libraries(test_three_computers PRIVATE GTest::gtest_main vil_test_process)
add_dependencies(test_three_computers vil-twin vil-planner vil-actuator vil-recorder)
vil_target_defaults(test_three_computers)
gtest_discover_tests(test_three_computers PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300
                                                     DISCOVERY_TIMEOUT 60)

# The MITM test: a relay on the bridge between two namespaces changes RTPS
# data (tests/mitm/); namespaces with fixed names, so never two at a time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(vil-test-rtps-tamper mitm/rtps_tamper.cpp)
target_link_libraries(vil-test-rtps-tamper PRIVATE PkgConfig::NETFILTER_QUEUE)
vil_target_defaults(vil-test-rtps-tamper)
add_executable(test_mitm integration/test_mitm.cpp)
target_link_libraries(test_mitm PRIVATE GTest::gtest_main vil_test_process nlohmann_json::nlohmann_json)
target_compile_definitions(test_mitm PRIVATE VIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_mitm vil vil-twin vil-planner vil-actuator vil-recorder vil-test-rtps-tamper)
vil_target_defaults(test_mitm)
gtest_discover_tests(test_mitm PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300 DISCOVERY_TIMEOUT 60)

# Fuzz tier: a bounded libFuzzer run of each target built by deploy/build.sh's clang build.
add_executable(make_fuzz_seeds fuzz/make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE vil_spat_core vil_j2735 vil_can)
target_compile_definitions(make_fuzz_seeds PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
vil_target_defaults(make_fuzz_seeds)
if(VIL_FUZZ)
  add_subdirectory(fuzz)
endif()
set(VIL_FUZZ_SECONDS 60 CACHE STRING "length of the J2735 fuzz run in the test command")
set(VIL_FUZZ_SHORT_SECONDS 30 CACHE STRING "length of the CAN and configuration fuzz runs")
foreach(corpus j2735 can config)
  set(seconds ${VIL_FUZZ_SHORT_SECONDS})
  if(corpus STREQUAL "j2735")
    set(seconds ${VIL_FUZZ_SECONDS})
  endif()
  add_test(NAME fuzz_${corpus}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_BINARY_DIR}/fuzz/bin/fuzz_${corpus} ${seconds}
                   $<TARGET_FILE:make_fuzz_seeds> ${corpus} ${PROJECT_BINARY_DIR}/fuzz_work/${corpus} ${VIL_VECTORS_DIR})
  set_tests_properties(fuzz_${corpus} PROPERTIES LABELS fuzz RUN_SERIAL TRUE TIMEOUT 300)
endforeach()

# Mutation tier: each mutant of the safety core (tests/mutation/mutate_safety.py)
# must fail the safety unit tests; the core's line and branch coverage is printed.
add_test(NAME mutation_safety_core
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutation/mutate_safety.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/common/can_gen ${PROJECT_BINARY_DIR}/mutation --cxx ${CMAKE_CXX_COMPILER})
set_tests_properties(mutation_safety_core PROPERTIES LABELS mutation RUN_SERIAL TRUE TIMEOUT 600)

# Drill tier: each drill of the catalogue (vil drill --list) starts the stack in
# real time, injects its fault and judges the response from the recording.
set(VIL_DRILLS planner_kill planner_kill_in_lane_change planner_stop reset_without_engage twin_kill can_silence_commands can_silence_sensors can_frozen_counter
               can_bad_checksum can_spaced_corruption can_counter_error_then_silence can_wrong_length can_delay_sensors_20ms can_delay_sensors_200ms
               can_stuck_vehicle_speed dds_loss_30 rogue_nan_command rogue_out_of_range_command
               rogue_stale_command rogue_future_command rogue_plausible_command j2735_malformed_burst stale_spat rsu_clock_jump planner_partition)
foreach(drill ${VIL_DRILLS})
  add_test(NAME drill_${drill} COMMAND vil drill ${drill} --dir ${PROJECT_BINARY_DIR}/drills)
  set_tests_properties(drill_${drill} PROPERTIES LABELS drill RUN_SERIAL TRUE TIMEOUT 180)
endforeach()
add_test(NAME drill_catalogue_is_tested COMMAND ${CMAKE_COMMAND} -DVIL=$<TARGET_FILE:vil> "-DDRILLS=${VIL_DRILLS}"
                                                -P ${CMAKE_CURRENT_SOURCE_DIR}/drill/check_catalogue.cmake)
set_tests_properties(drill_catalogue_is_tested PROPERTIES LABELS drill)

# The systemd unit templates of deploy/systemd, against this build's binaries.
add_test(NAME systemd_units_verify COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/verify_systemd_units.sh
                                           ${VIL_DEPLOY_DIR}/systemd ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(systemd_units_verify PROPERTIES LABELS integration)

# Hardware tier: SocketCAN on a real vcan0, natively or in a qemu VM (tests/hardware/run_tier.sh).
add_executable(test_socketcan hardware/test_socketcan.cpp)
target_link_libraries(test_socketcan PRIVATE GTest::gtest_main vil_node vil_twin_core)
target_include_directories(test_socketcan PRIVATE support)
target_compile_definitions(test_socketcan PRIVATE VIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                  VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
add_dependencies(test_socketcan vil-actuator)
vil_target_defaults(test_socketcan)
add_test(NAME hardware_tier COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hardware/run_tier.sh ${PROJECT_BINARY_DIR}
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(hardware_tier PROPERTIES LABELS hardware RUN_SERIAL TRUE TIMEOUT 300)
