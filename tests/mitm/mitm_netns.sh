#!/usr/bin/env bash
# The MITM test's network: two computers, "vil-mitm-left" (10.83.0.1) and
# "vil-mitm-right" (10.83.0.2), whose only link is a bridge inside a third
# namespace, "vil-mitm-mid". Every UDP packet the bridge forwards goes
# through iptables' NFQUEUE 0 there, where vil-test-rtps-tamper takes it
# (--queue-bypass: packets pass unchanged while no relay listens).
#
# Usage (root): mitm_netns.sh up | down
set -euo pipefail
left=vil-mitm-left mid=vil-mitm-mid right=vil-mitm-right
down() {
  for ns in $left $right $mid; do
    if ip netns pids "$ns" >/dev/null 2>&1; then
      for p in $(ip netns pids "$ns"); do kill -KILL "$p" 2>/dev/null || true; done
    fi
    ip netns del "$ns" 2>/dev/null || true
  done
}
up() {
  ip netns add $left
  ip netns add $mid
  ip netns add $right
  ip link add eth0 netns $left type veth peer name to-left netns $mid
  ip link add eth0 netns $right type veth peer name to-right netns $mid
  ip -n $mid link add br0 type bridge mcast_snooping 0
  for dev in to-left to-right; do ip -n $mid link set $dev master br0 up; done
  ip -n $mid link set br0 up
  # Bridged IPv4 goes through iptables (br_netfilter), per namespace.
  ip netns exec $mid sysctl -q -w net.bridge.bridge-nf-call-iptables=1
  ip netns exec $mid iptables -A FORWARD -p udp -j NFQUEUE --queue-num 0 --queue-bypass
  local n=1
  for ns in $left $right; do
    ip -n $ns link set lo up
    ip -n $ns addr add 10.83.0.$n/24 dev eth0
    ip -n $ns link set eth0 up multicast on
    # DDS discovery is multicast: out of eth0.
    ip -n $ns route add 224.0.0.0/4 dev eth0
    n=$((n + 1))
  done
}
[[ $EUID -eq 0 ]] || { echo "mitm_netns: needs root (network namespaces)" >&2; exit 2; }
case "${1:-}" in
  up) down; up ;;
  down) down ;;
  *) echo "usage: mitm_netns.sh up | down" >&2; exit 2 ;;
esac
