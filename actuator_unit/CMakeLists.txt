add_library(vil_actuator_control STATIC control/src/actuator_controller.cpp)
target_include_directories(vil_actuator_control PUBLIC control/include)
vil_target_defaults(vil_actuator_control)

add_library(vil_safety STATIC safety/src/fail_safe.cpp safety/src/e2e_check.cpp safety/src/vehicle_frames.cpp)
target_include_directories(vil_safety PUBLIC safety/include)
target_link_libraries(vil_safety PUBLIC vil_can)
vil_target_defaults(vil_safety)

# The `actuator` section of actuator.yaml, for the node and the safety core's tests.
add_library(vil_actuator_config STATIC node/src/actuator_config.cpp)
target_include_directories(vil_actuator_config PUBLIC node/include)
target_link_libraries(vil_actuator_config PUBLIC vil_safety vil_actuator_control vil_config)
vil_target_defaults(vil_actuator_config)

add_executable(vil-actuator node/src/main.cpp)
target_link_libraries(vil-actuator PRIVATE vil_actuator_config vil_node_can)
vil_target_defaults(vil-actuator)
