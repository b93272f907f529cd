#!/usr/bin/env bash
# The README's test command: installs what is needed, builds from nothing,
# and runs every test tier that is part of the default suite, then the
# sanitizer tier: the unit and integration tests again, built with ASan and
# UBSan (build/sanitize), where any finding fails the test.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/deploy/setup.sh"
rm -rf "$root/build"
"$root/deploy/build.sh"
cd "$root/build"
status=0
# bench is excluded: benchmarks print figures and are run on purpose.
ctest --output-on-failure --label-exclude bench -j 2 "$@" || status=$?
echo "test: the sanitizer tier (ASan + UBSan): unit and integration"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
asan="detect_leaks=1:strict_string_checks=1"
ASAN_OPTIONS="${ASAN_OPTIONS:-$asan}" \
  ctest --test-dir "$root/build/sanitize" --output-on-failure -L '^unit$' -j 2 "$@" || status=$?
# Fast DDS 2.9.1 deletes a statistics object through a base pointer of
# another size when a reader goes (RTPSReader's destructor, inside the
# library): the integration tier, where the real participants run, cannot
# check sized deletes. Everything else stays on. One test at a time: an
# integration test runs up to four instrumented processes with real-time
# loops, and two such tests at once overload two cores (stalls past the
# actuator unit's timeouts, discovery late by seconds).
ASAN_OPTIONS="${ASAN_OPTIONS:-$asan:new_delete_type_mismatch=0}" \
  ctest --test-dir "$root/build/sanitize" --output-on-failure -L '^integration$' -j 1 "$@" || status=$?
exit $status
