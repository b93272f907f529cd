# libFuzzer targets: configured only in the clang build of deploy/build.sh
# (-DVIL_FUZZ=ON, every target compiled with -fsanitize=fuzzer-no-link,address,undefined).
add_executable(fuzz_j2735 fuzz_j2735.cpp)
target_link_libraries(fuzz_j2735 PRIVATE vil_spat_core vil_j2735)
target_link_options(fuzz_j2735 PRIVATE -fsanitize=fuzzer)
