# libFuzzer targets: configured only in the clang build of deploy/build.sh
# (-DVIL_FUZZ=ON, every target compiled with -fsanitize=fuzzer-no-link,address,undefined).
add_executable(fuzz_j2735 fuzz_j2735.cpp)
target_link_libraries(fuzz_j2735 PRIVATE vil_spat_core vil_j2735)
add_executable(fuzz_can fuzz_can.cpp)
target_link_libraries(fuzz_can PRIVATE vil_can)
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE vil_spat_core vil_twin_core vil_config)
foreach(t fuzz_j2735 fuzz_can fuzz_config)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
