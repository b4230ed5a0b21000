#!/bin/sh
# PID 1 of a user-mode-linux kernel (see run.sh): sets up SocketCAN (can, can-raw, can-dev,
# vcan modules; vcan0 up), loopback and /dev/shm, runs the command in $irpos_dir/env.sh, writes
# its exit code to $irpos_dir/result on the host file system (UML's own exit code says nothing
# about the test) and powers off. `irpos_dir` comes from the kernel command line, and so does
# the optional `irpos_net=DEV,ADDR/PREFIX`: that network device (a TAP link to the host given
# to the kernel, run.sh's IRPOS_UML_ARGS) gets the address and is brought up.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export HOME=/root
dir="$irpos_dir"
result="$dir/result"
fail() {
  echo "setup failed: $*" > "$result"
  sync
  poweroff -f
}
[ -d "$dir" ] || poweroff -f
mount -t proc proc /proc || fail "mount /proc"
mount -t sysfs sysfs /sys || fail "mount /sys"
mkdir -p /dev/shm || fail "mkdir /dev/shm"  # /dev is UML's own devtmpfs
mount -t tmpfs tmpfs /dev/shm || fail "mount /dev/shm"
modules="/usr/lib/uml/modules/$(uname -r)/kernel"
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko \
         drivers/net/can/vcan.ko; do
  insmod "$modules/$m" || fail "insmod $modules/$m"
done
ip link set lo up || fail "lo up"
if [ -n "${irpos_net:-}" ]; then
  net_dev=${irpos_net%%,*}
  ip addr add "${irpos_net#*,}" dev "$net_dev" && ip link set up "$net_dev" ||
    fail "irpos_net=$irpos_net"
fi
ip link add dev vcan0 type vcan && ip link set up vcan0 || fail "vcan0"
. "$dir/env.sh"  # sets irpos_cmd
cd "$dir" || fail "cd $dir"
eval "$irpos_cmd" > "$dir/driver.log" 2>&1
echo "rc=$?" > "$result"
sync
poweroff -f
