#!/usr/bin/env bash
# The hardware tier: build/bin/test_socketcan on a real vcan0. Natively when
# this kernel has CAN (a vcan link can be created here), otherwise inside a
# qemu VM (software emulation) booted from Debian's kernel package with the
# can, can-raw, can-dev and vcan modules; its initramfs holds busybox,
# iproute2's ip, can-utils' candump, the test and vil-actuator with their
# shared libraries, and the configuration they read (DESIGN.md, "CAN").
# Usage: run_tier.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1" src="$2"
bin="$build/bin"
work="$build/hardware_vm"

if ip link show vcan0 > /dev/null 2>&1 || ip link add dev vcan0 type vcan 2> /dev/null; then
  ip link set vcan0 up
  echo "hardware tier: native vcan0"
  exec "$bin/test_socketcan"
fi
for tool in qemu-system-x86_64 busybox cpio candump apt-get dpkg; do
  command -v "$tool" > /dev/null || { echo "hardware tier: $tool missing (deploy/setup.sh installs it)" >&2; exit 1; }
done
echo "hardware tier: no CAN in this kernel ($(uname -r)); booting a qemu VM with vcan0"

# Debian's kernel: the package linux-image-amd64 points at, downloaded once per build.
package="$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')"
[ -n "$package" ] || { echo "hardware tier: apt knows no linux-image-amd64 (apt-get update?)" >&2; exit 1; }
mkdir -p "$work/kernel"
if ! ls "$work/kernel/$package"_*.deb > /dev/null 2>&1; then
  (cd "$work/kernel" && apt-get download "$package" 2>&1 | grep -v "unsandboxed" || true)
fi
deb="$(ls "$work/kernel/$package"_*.deb | head -1)"
rm -rf "$work/kernel/root" && dpkg -x "$deb" "$work/kernel/root"
vmlinuz="$(ls "$work/kernel/root/boot/vmlinuz-"* | head -1)"
modules="$(ls -d "$work/kernel/root/lib/modules/"* | head -1)"

root="$work/initramfs"
# /tmp stays part of the (writable) initramfs: the build may live under /tmp.
rm -rf "$root" && mkdir -p "$root"/{bin,proc,sys,dev,tmp,modules,etc}
cp /bin/busybox "$root/bin/busybox"
for applet in sh mount mkdir insmod poweroff sleep cat echo; do ln -s busybox "$root/bin/$applet"; done
copy_with_libs() {
  cp --parents -L "$1" "$root"
  ldd "$1" | grep -o '/[^ ]*' | while read -r lib; do cp --parents -L "$lib" "$root"; done
}
for f in "$(command -v ip)" "$(command -v candump)" "$bin/test_socketcan" "$bin/vil-actuator"; do
  copy_with_libs "$f"
done
cp --parents "$src/deploy/qos/vil_qos.xml" "$src/deploy/config/actuator.yaml" "$root"
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  cp "$modules/kernel/$m" "$root/modules/"
done
cat > "$root/init" << INIT
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mkdir -p /dev/shm
mount -t tmpfs shm /dev/shm
for m in can can-raw can-dev vcan; do insmod /modules/\$m.ko; done
ip link set lo up
ip link add dev vcan0 type vcan && ip link set vcan0 up
cd /tmp
HOME=/tmp PATH=/bin:/usr/bin:/sbin:/usr/sbin $bin/test_socketcan
echo "VIL_HARDWARE_TIER_RC=\$?"
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) > "$work/initramfs.gz"

timeout 240 qemu-system-x86_64 -m 1024 -smp 2 -nographic -no-reboot -kernel "$vmlinuz" -initrd "$work/initramfs.gz" \
  -append "console=ttyS0 panic=-1 quiet" | tee "$work/console.log"
rc="$(grep -a -o 'VIL_HARDWARE_TIER_RC=[0-9]*' "$work/console.log" | tail -1 | cut -d= -f2)"
[ -n "$rc" ] || { echo "hardware tier: the VM ended without a result (see $work/console.log)" >&2; exit 1; }
exit "$rc"
