#!/usr/bin/env bash
# The README's run command: installs what is needed, builds, and runs the
# main job on embedded defaults: the paper's experiment (vil experiment:
# baseline and proposed strategy on the same 4 traffic seeds of the default
# 4 km scenario, lockstep, libsumo in-process, DDS on this host). Extra
# arguments go to `vil experiment` (e.g. --runs 10, --strategies ...).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/deploy/setup.sh"
VIL_SANITIZE=0 "$root/deploy/build.sh"  # the sanitizer tree is for the tests
mkdir -p "$root/build/runs"
# The settings are deploy/config/experiment.yaml's; VIL_DURATION_S, if set, caps each run.
exec "$root/build/bin/vil" experiment ${VIL_DURATION_S:+--duration-s "$VIL_DURATION_S"} "$@"
