cmake_minimum_required(VERSION 3.22)
project(vil_runtime VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The libFuzzer build (deploy/build.sh, clang, into build/fuzz): everything
# instrumented for coverage and checked by ASan and UBSan.
option(VIL_FUZZ "build the libFuzzer targets (clang only)" OFF)
if(VIL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The sanitizer tier (deploy/build.sh, into build/sanitize): every target
# checked by ASan and UBSan, the first finding aborting the process.
option(VIL_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(VIL_SANITIZE)
  # GCC's flow analysis reports uninitialized reads inside libstdc++ (std::regex,
  # std::function) under ASan's instrumentation that are not there without it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

# Project code is built with warnings as errors; generated code (fastddsgen)
# is compiled in its own target without these flags because we do not own it.
set(VIL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(GTest REQUIRED)

# Compiled-in location of the default configuration, QoS and scenario files,
# so that every binary runs from a fresh build with no arguments.
set(VIL_DEPLOY_DIR ${PROJECT_SOURCE_DIR}/deploy)
# Scenario networks built by netconvert at build time (deploy/CMakeLists.txt).
set(VIL_SCENARIO_BUILD_DIR ${PROJECT_BINARY_DIR}/scenarios)

function(vil_target_defaults target)
  target_compile_options(${target} PRIVATE ${VIL_WARNINGS})
endfunction()

enable_testing()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(planner_pc)
add_subdirectory(actuator_unit)
add_subdirectory(twin_env)
add_subdirectory(deploy)
add_subdirectory(tests)
