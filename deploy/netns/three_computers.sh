#!/usr/bin/env bash
# The paper's three computers on one Linux host: three network namespaces
# on a private subnet joined by a bridge, one process in each, DDS over UDP
# between them and the vehicle's CAN link as CAN over UDP across them.
#
#   laptop     10.77.0.1  vil-twin (SUMO, virtual vehicle) and vil-recorder
#   rugged-pc  10.77.0.2  vil-planner
#   mabx       10.77.0.3  vil-actuator
#
# Usage (root): three_computers.sh [--duration-s S] [--domain D] [--record FILE]
#                                  [--scenario FILE] [--logs DIR] [--keep-up]
#        three_computers.sh up          only the network (for drills and by-hand runs)
#        three_computers.sh down        removes whatever a run left behind
# Everything is torn down at the end, also after a failure or Ctrl-C.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
bin="${VIL_BIN_DIR:-$here/../../build/bin}"
subnet=10.77.0
bridge=vilbr0
hosts=(laptop rugged-pc mabx)
declare -A address=([laptop]=$subnet.1 [rugged-pc]=$subnet.2 [mabx]=$subnet.3)
can_port_vehicle=29990
can_port_actuator=29991

duration_s=20
domain=78
record=""
scenario=""
logs="$(mktemp -d /tmp/vil-three-computers-XXXXXX)"
keep_up=false

die() { echo "three_computers: $*" >&2; exit 2; }

teardown() {
  for h in "${hosts[@]}"; do
    if ip netns pids "$h" >/dev/null 2>&1; then
      for p in $(ip netns pids "$h"); do kill -TERM "$p" 2>/dev/null || true; done
    fi
  done
  sleep 1
  for h in "${hosts[@]}"; do
    if ip netns pids "$h" >/dev/null 2>&1; then
      for p in $(ip netns pids "$h"); do kill -KILL "$p" 2>/dev/null || true; done
    fi
    ip netns del "$h" 2>/dev/null || true
    ip link del "veth-$h" 2>/dev/null || true
  done
  ip link del "$bridge" 2>/dev/null || true
}

setup() {
  ip link add "$bridge" type bridge mcast_snooping 0
  ip link set "$bridge" up
  for h in "${hosts[@]}"; do
    ip netns add "$h"
    ip link add "veth-$h" type veth peer name eth0 netns "$h"
    ip link set "veth-$h" master "$bridge" up
    ip -n "$h" link set lo up
    ip -n "$h" addr add "${address[$h]}/24" dev eth0
    ip -n "$h" link set eth0 up multicast on
    # DDS discovery is multicast (239.255.0.1): route it out of eth0.
    ip -n "$h" route add 224.0.0.0/4 dev eth0
  done
}

case "${1:-}" in
  down) teardown; exit 0 ;;
  up) [[ $EUID -eq 0 ]] || die "needs root (network namespaces)"; teardown; setup; exit 0 ;;
esac
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration-s) duration_s="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --record) record="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --logs) logs="$2"; mkdir -p "$logs"; shift 2 ;;
    --keep-up) keep_up=true; shift ;;
    *) die "unknown option '$1' (see the header of $0)" ;;
  esac
done
[[ $EUID -eq 0 ]] || die "needs root (network namespaces)"
for p in vil-twin vil-planner vil-actuator vil-recorder; do
  [[ -x "$bin/$p" ]] || die "no $bin/$p: build first (deploy/build.sh) or set VIL_BIN_DIR"
done

teardown
trap teardown EXIT
trap 'exit 130' INT TERM
setup

peers=vil-twin,vil-planner,vil-actuator
[[ -n "$record" ]] && peers="$peers,vil-recorder"
common=(--domain "$domain" --mode realtime --transport udp --peers "$peers")
pids=()
start() {  # start HOST LOG PROGRAM ARGS...
  local h="$1" log="$2"; shift 2
  ip netns exec "$h" "$@" >"$logs/$log.log" 2>&1 &
  pids+=("$!")
}
if [[ -n "$record" ]]; then
  rm -f "$record" "$record-wal" "$record-shm"
  start laptop vil-recorder "$bin/vil-recorder" "${common[@]}" --output "$record"
fi
twin_args=("${common[@]}" --can-bus "udp:${address[laptop]}:$can_port_vehicle,${address[mabx]}:$can_port_actuator")
[[ -n "$scenario" ]] && twin_args+=(--scenario "$scenario")
start laptop vil-twin "$bin/vil-twin" "${twin_args[@]}"
start rugged-pc vil-planner "$bin/vil-planner" "${common[@]}"
start mabx vil-actuator "$bin/vil-actuator" "${common[@]}" \
  --can-bus "udp:${address[mabx]}:$can_port_actuator,${address[laptop]}:$can_port_vehicle"
echo "three_computers: laptop, rugged-pc and mabx up on $subnet.0/24, domain $domain; logs in $logs"

deadline=$((SECONDS + ${duration_s%.*}))
failed=0
while [[ $SECONDS -lt $deadline ]]; do
  for p in "${pids[@]}"; do
    if ! kill -0 "$p" 2>/dev/null; then
      wait "$p" || true
      echo "three_computers: a process exited early (see $logs)" >&2
      failed=1
      break 2
    fi
  done
  sleep 0.2
done
if $keep_up && [[ $failed -eq 0 ]]; then
  echo "three_computers: --keep-up: Ctrl-C tears down"
  wait
fi
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
code=0
for p in "${pids[@]}"; do
  if ! wait "$p"; then code=1; fi
done
for l in "$logs"/*.log; do
  echo "three_computers: $(basename "$l" .log): $(grep -c . "$l") log lines"
done
[[ $failed -eq 0 && $code -eq 0 ]] && echo "three_computers: completed" || echo "three_computers: FAILED" >&2
[[ $failed -eq 0 && $code -eq 0 ]]
