#!/usr/bin/env bash
# The README's run command: installs what is needed, builds, and runs the
# main job on embedded defaults (lockstep, the default scenario).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/deploy/setup.sh"
"$root/deploy/build.sh"
mkdir -p "$root/build/runs"
rec="$root/build/runs/run-$(date +%Y%m%d-%H%M%S).db"
exec "$root/build/bin/vil" run --mode lockstep --duration-s "${VIL_DURATION_S:-1500}" --record "$rec" "$@"
