#!/usr/bin/env bash
# A bounded libFuzzer run: TARGET SECONDS SEED_TOOL CORPUS WORK_DIR [VECTORS_DIR].
# Fails on a crash, a leak, a timeout (hang) or a missing fuzz build.
set -euo pipefail
target="$1" seconds="$2" seed_tool="$3" corpus="$4" work="$5" vectors="${6:-}"
if [ ! -x "$target" ]; then
  echo "run_fuzz: $target is missing: deploy/build.sh builds the fuzz targets with clang into build/fuzz" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
"$seed_tool" "$corpus" "$work/corpus" $vectors
echo "run_fuzz: $(ls "$work/corpus" | wc -l) seeds, ${seconds} s"
"$target" "$work/corpus" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" 2>&1 | tail -n 25
