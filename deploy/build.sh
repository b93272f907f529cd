#!/usr/bin/env bash
# Configures and builds the project into build/ (binaries in build/bin/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${VIL_JOBS:-2}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE="${VIL_BUILD_TYPE:-RelWithDebInfo}"
cmake --build "$root/build" -j "$jobs"
# The sanitizer tier: everything again with ASan and UBSan, into build/sanitize
# (the test command runs its unit and integration tests). VIL_SANITIZE=0 skips it.
if [ "${VIL_SANITIZE:-1}" != "0" ]; then
  cmake -S "$root" -B "$root/build/sanitize" -DVIL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
  cmake --build "$root/build/sanitize" -j "$jobs"
fi
# The libFuzzer targets, built with clang (instrumented, ASan + UBSan) into build/fuzz.
if command -v clang++ > /dev/null; then
  cmake -S "$root" -B "$root/build/fuzz" -DVIL_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
  cmake --build "$root/build/fuzz" --target fuzz_j2735 fuzz_can fuzz_config -j "$jobs"
else
  echo "build: clang++ not found: no fuzz targets (the fuzz tests will fail); run deploy/setup.sh" >&2
fi
