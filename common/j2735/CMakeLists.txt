set(VIL_J2735_ASN ${CMAKE_CURRENT_SOURCE_DIR}/asn/J2735-SPAT-MAP.asn)
set(VIL_J2735_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/asn1c_gen)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VIL_J2735_ASN}
                                                               ${CMAKE_CURRENT_SOURCE_DIR}/asn/patch_skeletons.cmake)
find_program(ASN1C_EXECUTABLE asn1c REQUIRED)
file(REMOVE_RECURSE ${VIL_J2735_GEN_DIR})
file(MAKE_DIRECTORY ${VIL_J2735_GEN_DIR})
execute_process(
  COMMAND ${ASN1C_EXECUTABLE} -fcompound-names -gen-PER ${VIL_J2735_ASN}
  WORKING_DIRECTORY ${VIL_J2735_GEN_DIR}
  RESULT_VARIABLE asn1c_result
  OUTPUT_VARIABLE asn1c_output
  ERROR_VARIABLE asn1c_output)
if(NOT asn1c_result EQUAL 0)
  message(FATAL_ERROR "asn1c failed on ${VIL_J2735_ASN}:\n${asn1c_output}")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/asn/patch_skeletons.cmake)
vil_patch_asn1c_skeletons(${VIL_J2735_GEN_DIR})
vil_patch_asn1c_inherited_checks(${VIL_J2735_GEN_DIR})
vil_patch_asn1c_shifts(${VIL_J2735_GEN_DIR})
vil_patch_asn1c_debug_macro(${VIL_J2735_GEN_DIR})
file(GLOB VIL_J2735_GEN_SOURCES ${VIL_J2735_GEN_DIR}/*.c)
list(FILTER VIL_J2735_GEN_SOURCES EXCLUDE REGEX "converter-sample\\.c$")

add_library(vil_j2735_asn STATIC ${VIL_J2735_GEN_SOURCES})
target_include_directories(vil_j2735_asn SYSTEM PUBLIC ${VIL_J2735_GEN_DIR})
target_compile_options(vil_j2735_asn PRIVATE -w)
# asn1c's headers define _BSD_SOURCE, which glibc deprecates in favour of this.
target_compile_definitions(vil_j2735_asn PUBLIC _DEFAULT_SOURCE)
set_target_properties(vil_j2735_asn PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(vil_j2735 STATIC src/j2735.cpp src/j2735_spat.cpp src/j2735_map.cpp src/ieee1609.cpp src/time_mark.cpp
                             src/hex.cpp src/json.cpp)
target_include_directories(vil_j2735 PUBLIC include)
target_link_libraries(vil_j2735 PUBLIC vil_core nlohmann_json::nlohmann_json PRIVATE vil_j2735_asn)
vil_target_defaults(vil_j2735)
