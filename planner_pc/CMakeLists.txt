find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(vil_planner_core STATIC core/src/lane_selector.cpp core/src/nlp_ipopt.cpp
                                    core/src/lane_keeping.cpp core/src/energy_fit.cpp core/src/tracking_mpc.cpp core/src/lane_change.cpp core/src/planner_core.cpp)
target_include_directories(vil_planner_core PUBLIC core/include)
target_link_libraries(vil_planner_core PUBLIC PkgConfig::IPOPT Eigen3::Eigen)
# Ipopt headers are not warning-clean under our flags.
target_include_directories(vil_planner_core SYSTEM PUBLIC ${IPOPT_INCLUDE_DIRS})
vil_target_defaults(vil_planner_core)

add_executable(vil-planner node/src/main.cpp)
target_link_libraries(vil-planner PRIVATE vil_planner_core vil_node)
vil_target_defaults(vil-planner)

add_executable(vil-energy-fit tools/vil_energy_fit.cpp)
target_link_libraries(vil-energy-fit PRIVATE vil_planner_core CLI11::CLI11)
vil_target_defaults(vil-energy-fit)
