#!/usr/bin/env bash
# The README's test command: installs what is needed, builds from nothing,
# and runs every test tier that is part of the default suite.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/deploy/setup.sh"
rm -rf "$root/build"
"$root/deploy/build.sh"
cd "$root/build"
# bench is excluded: benchmarks print figures and are run on purpose.
ctest --output-on-failure --label-exclude bench -j 2 "$@"
