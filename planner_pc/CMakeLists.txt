find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(vil_planner_core STATIC core/src/lane_selector.cpp core/src/nlp_ipopt.cpp
                                    core/src/lane_keeping.cpp core/src/energy_fit.cpp core/src/tracking_mpc.cpp core/src/lane_change.cpp core/src/planner_core.cpp
                                    core/src/lane_change_requests.cpp core/src/lane_planner.cpp
                                    core/src/collision_guard.cpp)
target_include_directories(vil_planner_core PUBLIC core/include)
# The strategies' names alone (header-only), for the programs that name a strategy without planning.
add_library(vil_planner_strategy INTERFACE)
target_include_directories(vil_planner_strategy INTERFACE core/include)
target_link_libraries(vil_planner_core PUBLIC PkgConfig::IPOPT Eigen3::Eigen)
# Ipopt headers are not warning-clean under our flags.
target_include_directories(vil_planner_core SYSTEM PUBLIC ${IPOPT_INCLUDE_DIRS})
vil_target_defaults(vil_planner_core)

# The planner's inputs from its topics and the planner snapshot (without the
# solvers: vil dump exports snapshots; Eigen for the core's headers).
add_library(vil_planner_io STATIC node/src/planner_inputs.cpp node/src/planner_snapshot.cpp)
target_include_directories(vil_planner_io PUBLIC node/include)
target_link_libraries(vil_planner_io PUBLIC vil_planner_strategy vil_config vil_msgs yaml-cpp fmt::fmt Eigen3::Eigen)
vil_target_defaults(vil_planner_io)

# Configuration shared by the node and the offline tools.
add_library(vil_planner_config STATIC node/src/planner_config.cpp)
target_include_directories(vil_planner_config PUBLIC node/include)
target_link_libraries(vil_planner_config PUBLIC vil_planner_core vil_planner_io vil_config)
vil_target_defaults(vil_planner_config)

add_executable(vil-planner node/src/main.cpp)
target_link_libraries(vil-planner PRIVATE vil_planner_config vil_node)
vil_target_defaults(vil-planner)

add_executable(vil-energy-fit tools/vil_energy_fit.cpp)
target_link_libraries(vil-energy-fit PRIVATE vil_planner_core vil_dds vil_recording CLI11::CLI11)
vil_target_defaults(vil-energy-fit)

add_executable(vil-plan tools/vil_plan.cpp)
target_link_libraries(vil-plan PRIVATE vil_planner_config nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(vil-plan PRIVATE VIL_DEPLOY_DIR="${VIL_DEPLOY_DIR}")
vil_target_defaults(vil-plan)
