#!/usr/bin/env bash
# Fetches Debian's own amd64 kernel (the package linux-image-amd64 depends on, resolved now since
# the name changes with Debian updates) and extracts the kernel image and the CAN modules for the
# real-kernel SocketCAN test. Idempotent; prints the cache folder.
#   cache layout: $TT_VM_CACHE/<kernel-version>/{vmlinuz,modules/*.ko}, and $TT_VM_CACHE/current -> it
set -euo pipefail
cache=${TT_VM_CACHE:-/var/cache/tt-vm}
mkdir -p "$cache"
pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: \(linux-image-[^ ]*\)$/\1/p' | head -1)
if [ -z "$pkg" ]; then
  echo "fetch-kernel: cannot resolve the package behind linux-image-amd64 (run apt-get update)" >&2
  exit 1
fi
ver=${pkg#linux-image-}
dest="$cache/$ver"
if [ -f "$dest/vmlinuz" ] && [ -f "$dest/modules/can-raw.ko" ]; then
  ln -sfn "$dest" "$cache/current"
  echo "$dest"
  exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download -qq "$pkg" >/dev/null)
dpkg-deb -x "$work"/"$pkg"_*.deb "$work/x"
mkdir -p "$dest/modules"
cp "$work/x/boot/vmlinuz-$ver" "$dest/vmlinuz"
for m in drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko net/can/can.ko net/can/can-raw.ko; do
  src="$work/x/lib/modules/$ver/kernel/$m"
  if [ -f "$src" ]; then
    cp "$src" "$dest/modules/"
  elif [ -f "$src.xz" ]; then
    xz -dc "$src.xz" > "$dest/modules/$(basename "$m")"
  else
    echo "fetch-kernel: module $m missing from $pkg" >&2
    exit 1
  fi
done
ln -sfn "$dest" "$cache/current"
echo "$dest"
