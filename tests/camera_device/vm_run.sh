#!/usr/bin/env bash
# Runs WORKDIR/guest.sh as root inside a small virtual machine (QEMU, software emulation) that
# boots Debian's own kernel with this machine's root filesystem mounted read-only over 9p, so
# the guest runs the very binaries built here. Its kernel can load drivers that a container
# cannot, such as vivid, the kernel's virtual video device. WORKDIR is shared read-write and is
# the guest's only writable folder (HOME and TMPDIR point to it); nothing of the host's is
# hidden, so a build under /tmp runs too.
# The guest's output goes to WORKDIR/guest.log, its exit status to WORKDIR/guest.rc.
#
# Usage: vm_run.sh WORKDIR [TIMEOUT_S]
# Needs qemu-system-x86, linux-image-amd64 and busybox-static (scripts/install-deps.sh).
set -euo pipefail
work=$(realpath "$1")
limit=${2:-600}
[ -f "$work/guest.sh" ] || { echo "vm_run: $work/guest.sh: no such file" >&2; exit 2; }
command -v qemu-system-x86_64 > /dev/null || { echo "vm_run: qemu-system-x86_64 not found (package qemu-system-x86)" >&2; exit 2; }
[ -x /bin/busybox ] || { echo "vm_run: /bin/busybox not found (package busybox-static)" >&2; exit 2; }

# The newest installed kernel that has the vivid module.
kernel=""
for k in $(ls -1 /boot/vmlinuz-* 2> /dev/null | sort -V -r); do
  v=${k#/boot/vmlinuz-}
  if ls /lib/modules/"$v"/kernel/drivers/media/test-drivers/vivid/vivid.ko* > /dev/null 2>&1; then kernel=$k; break; fi
done
[ -n "$kernel" ] || { echo "vm_run: no kernel in /boot with the vivid module (package linux-image-amd64)" >&2; exit 2; }
ver=${kernel#/boot/vmlinuz-}
mods=/lib/modules/$ver/kernel

# An initramfs of busybox and the modules that mount the host's root over virtio-9p.
ir=$(mktemp -d)
trap 'rm -rf "$ir"' EXIT
mkdir -p "$ir"/{bin,mods,dev,proc,sys,root}
cp /bin/busybox "$ir/bin/"
order="virtio_ring virtio virtio_pci_legacy_dev virtio_pci_modern_dev virtio_pci netfs fscache 9pnet 9pnet_virtio 9p"
for m in $order; do
  f=$(find "$mods/drivers/virtio" "$mods/fs" "$mods/net/9p" -name "$m.ko*" 2> /dev/null | head -n 1)
  # Built into the kernel when there is no module: nothing to load.
  case "$f" in
    "") ;;
    *.ko) cp "$f" "$ir/mods/$m.ko" ;;
    *.ko.xz) xz -dc "$f" > "$ir/mods/$m.ko" ;;
    *.ko.zst) zstd -dcq "$f" > "$ir/mods/$m.ko" ;;
  esac
done
cat > "$ir/init" << EOF
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in $order; do [ -f /mods/\$m.ko ] && insmod /mods/\$m.ko; done
mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 hostroot /root || echo "vm_run: cannot mount the host's root"
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 work /root$work || echo "vm_run: cannot mount $work"
mount -t proc proc /root/proc; mount -t sysfs sys /root/sys; mount -t devtmpfs dev /root/dev
chroot /root /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=$work TMPDIR=$work \
  /bin/bash $work/guest.sh > /root$work/guest.log 2>&1
echo \$? > /root$work/guest.rc
sync
poweroff -f
EOF
chmod +x "$ir/init"
(cd "$ir" && find . | cpio -o -H newc 2> /dev/null | gzip -1 > initramfs.gz)

rm -f "$work/guest.rc" "$work/guest.log"
echo "vm_run: booting $kernel (software emulation) for $work/guest.sh"
set +e
timeout "$limit" qemu-system-x86_64 -machine q35 -accel tcg,thread=multi -smp 2 -m 2048 \
  -kernel "$kernel" -initrd "$ir/initramfs.gz" -append "console=ttyS0 quiet panic=-1" \
  -nographic -no-reboot -net none -monitor none -serial file:"$work/console.log" \
  -fsdev local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap \
  -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot \
  -fsdev local,id=work,path="$work",security_model=none,multidevs=remap \
  -device virtio-9p-pci,fsdev=work,mount_tag=work < /dev/null
qrc=$?
set -e
[ "$qrc" -ne 124 ] || { echo "vm_run: the machine did not finish within $limit s" >&2; exit 3; }
[ -f "$work/guest.rc" ] || { echo "vm_run: the guest left no exit status; its console:" >&2; tail -n 20 "$work/console.log" >&2; exit 3; }
exit "$(cat "$work/guest.rc")"
