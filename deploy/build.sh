#!/usr/bin/env bash
# Configures and builds the project into build/ (binaries in build/bin/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${VIL_JOBS:-2}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE="${VIL_BUILD_TYPE:-RelWithDebInfo}"
cmake --build "$root/build" -j "$jobs"
