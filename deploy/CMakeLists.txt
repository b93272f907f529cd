add_executable(vil-recorder recorder/main.cpp)
target_link_libraries(vil-recorder PRIVATE vil_node vil_recording)
vil_target_defaults(vil-recorder)

add_executable(vil vil/main.cpp vil/supervisor.cpp)
target_link_libraries(vil PRIVATE vil_node vil_recording)
vil_target_defaults(vil)
