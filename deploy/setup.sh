#!/usr/bin/env bash
# Installs every Debian package the project needs. Idempotent: run it as
# often as you like (as root, or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake git python3 pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev coinor-libipopt-dev
  sumo
  can-utils iproute2 iptables libnetfilter-queue-dev qemu-system-x86 busybox-static cpio
  systemd rt-tests python3-matplotlib python3-numpy openssl faketime chromium
  asn1c
  clang libclang-rt-14-dev
  libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev libcli11-dev libsqlite3-dev sqlite3
  libgtest-dev libgmock-dev libbenchmark-dev
  munge slurmctld slurmd slurm-client
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
