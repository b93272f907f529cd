# Types for every topic are generated here at build time by fastddsgen; nothing
# generated is committed. The JSON printers and the message registry are
# generated from the same IDL by common/dds/codegen/idl_reflect.py.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(VIL_IDL_FILES header clock localization world spat route plan control vehicle actuator health fault operator)
set(VIL_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${VIL_IDL_GEN_DIR})

set(idl_paths "")
set(gen_sources "")
foreach(name IN LISTS VIL_IDL_FILES)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  list(APPEND idl_paths ${idl})
  set(outs ${VIL_IDL_GEN_DIR}/${name}.cxx ${VIL_IDL_GEN_DIR}/${name}.h
           ${VIL_IDL_GEN_DIR}/${name}PubSubTypes.cxx ${VIL_IDL_GEN_DIR}/${name}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${FASTDDSGEN} -cs -replace -d ${VIL_IDL_GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl}
    DEPENDS ${idl} ${CMAKE_CURRENT_SOURCE_DIR}/header.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${VIL_IDL_GEN_DIR}/${name}.cxx ${VIL_IDL_GEN_DIR}/${name}PubSubTypes.cxx)
endforeach()

add_custom_command(
  OUTPUT ${VIL_IDL_GEN_DIR}/vil_msg_reflect.hpp ${VIL_IDL_GEN_DIR}/vil_msg_reflect.cpp
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/common/dds/codegen/idl_reflect.py ${VIL_IDL_GEN_DIR} ${idl_paths}
  DEPENDS ${idl_paths} ${PROJECT_SOURCE_DIR}/common/dds/codegen/idl_reflect.py
  COMMENT "idl_reflect: JSON printers and message registry"
  VERBATIM)
add_custom_target(vil_msg_reflect_gen DEPENDS ${VIL_IDL_GEN_DIR}/vil_msg_reflect.hpp ${VIL_IDL_GEN_DIR}/vil_msg_reflect.cpp)
set(VIL_MSG_REFLECT_SOURCE ${VIL_IDL_GEN_DIR}/vil_msg_reflect.cpp PARENT_SCOPE)

# Generated code: not ours, so compiled without the project's -Werror set.
add_library(vil_msgs STATIC ${gen_sources})
target_include_directories(vil_msgs SYSTEM PUBLIC ${VIL_IDL_GEN_DIR})
target_link_libraries(vil_msgs PUBLIC fastrtps fastcdr)
target_compile_options(vil_msgs PRIVATE -w)
set_target_properties(vil_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
