add_library(vil_twin_core STATIC core/src/signal_plan.cpp core/src/corridor_world.cpp core/src/virtual_vehicle.cpp core/src/vehicle_can_link.cpp)
target_include_directories(vil_twin_core PUBLIC core/include)
target_link_libraries(vil_twin_core PUBLIC vil_core vil_config vil_can)
vil_target_defaults(vil_twin_core)

add_executable(vil-twin node/src/main.cpp)
target_link_libraries(vil-twin PRIVATE vil_twin_core vil_node)
vil_target_defaults(vil-twin)
