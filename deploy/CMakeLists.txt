add_executable(vil-recorder recorder/main.cpp)
target_link_libraries(vil-recorder PRIVATE vil_node vil_recording)
vil_target_defaults(vil-recorder)

add_executable(vil vil/main.cpp vil/supervisor.cpp vil/experiment.cpp vil/experiment_config.cpp vil/experiment_table.cpp
                   vil/run_metrics.cpp vil/stop_causes.cpp vil/domain_pick.cpp vil/cpu_slots.cpp vil/drill.cpp
                   vil/drill_catalogue.cpp vil/drill_verdict.cpp vil/latency.cpp vil/security_cost.cpp vil/slurm_executor.cpp)
target_link_libraries(vil PRIVATE vil_node vil_recording vil_j2735 vil_spat_udp vil_artifacts vil_twin_core
                                  vil_planner_io)
vil_target_defaults(vil)

# Scenario networks: netconvert builds each .net.xml from the plain XML kept
# in deploy/scenarios/<network>/ (see make_corridor.py) into the build tree.
find_program(NETCONVERT netconvert REQUIRED)
set(vil_networks corridor_4km corridor_1km corridor_sbend)
set(vil_network_outputs)
foreach(network ${vil_networks})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/${network})
  # Curved shapes written to netconvert's default 1 cm turn a 5 m chord's
  # heading by up to 0.003 rad, 7 % of a 150 m arc's curvature there; the
  # straight corridors' coordinates are exact at 1 cm.
  set(precision "")
  if(network STREQUAL "corridor_sbend")
    set(precision --precision 4)
  endif()
  set(out ${VIL_SCENARIO_BUILD_DIR}/${network}/corridor.net.xml)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${VIL_SCENARIO_BUILD_DIR}/${network}
    COMMAND ${NETCONVERT} --node-files ${src}/corridor.nod.xml --edge-files ${src}/corridor.edg.xml
            --connection-files ${src}/corridor.con.xml --tllogic-files ${src}/corridor.tll.xml
            --offset.disable-normalization true --no-turnarounds true --xml-validation never ${precision}
            --output-file ${out} --log ${VIL_SCENARIO_BUILD_DIR}/${network}/netconvert.log
    DEPENDS ${src}/corridor.nod.xml ${src}/corridor.edg.xml ${src}/corridor.con.xml ${src}/corridor.tll.xml
    COMMENT "netconvert: scenario network ${network}"
    VERBATIM)
  list(APPEND vil_network_outputs ${out})
endforeach()
add_custom_target(scenario_networks ALL DEPENDS ${vil_network_outputs})

# The raw Fast DDS baseline of `vil latency`.
add_executable(vil-dds-pingpong tools/dds_pingpong.cpp)
target_link_libraries(vil-dds-pingpong PRIVATE vil_node)
vil_target_defaults(vil-dds-pingpong)
