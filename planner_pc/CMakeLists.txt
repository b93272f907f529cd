add_library(vil_planner_core STATIC core/src/cruise_plan.cpp core/src/lane_selector.cpp)
target_include_directories(vil_planner_core PUBLIC core/include)
vil_target_defaults(vil_planner_core)

add_executable(vil-planner node/src/main.cpp)
target_link_libraries(vil-planner PRIVATE vil_planner_core vil_node)
vil_target_defaults(vil-planner)
