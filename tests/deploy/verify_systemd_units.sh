#!/usr/bin/env bash
# systemd-analyze verify on every unit template of deploy/systemd, with
# /opt/vil/bin pointed at this build's binaries: unit syntax, directives and
# the executables each ExecStart names.
set -euo pipefail
units="$1"
bin="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
instances=()
for u in "$units"/*@.service; do
  name="$(basename "$u")"
  sed "s|/opt/vil/bin|$bin|g" "$u" >"$work/$name"
  instances+=("$work/${name/@.service/@7.service}")
  cp "$work/$name" "${instances[-1]}"
done
[[ ${#instances[@]} -ge 5 ]] || { echo "expected five unit templates in $units" >&2; exit 1; }
# A refused configuration (exit 2) is not restarted into a loop.
for u in "$units"/*@.service; do
  if grep -q '^Restart=on-failure' "$u" && ! grep -q '^RestartPreventExitStatus=2$' "$u"; then
    echo "$(basename "$u"): Restart=on-failure without RestartPreventExitStatus=2" >&2
    exit 1
  fi
done
out="$(systemd-analyze verify --man=no "${instances[@]}" 2>&1 || true)"
# Only complaints about our units count (the host's own units may have theirs).
if grep -E "vil-[a-z-]+@7\.service" <<<"$out"; then
  exit 1
fi
echo "verified ${#instances[@]} units"
