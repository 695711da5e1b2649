#!/bin/sh
# Builds the .deb of a build folder with cpack and checks it without installing it: control
# fields, maintainer scripts, conffiles, the files and their contents, and the systemd unit.
#
# Usage: check_package.sh BUILD_DIR SOURCE_DIR daemon|no-daemon
# (no-daemon: the tree has no rigd target yet; the daemon's files are then not expected.)
set -eu

build=$1
source=$2
daemon=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/rig-package-check.XXXXXX")
trap 'rm -rf "$work"' EXIT

fail() {
  echo "check_package: $*" >&2
  exit 1
}

cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log" >&2; fail "cpack failed"; }
arch=$(dpkg --print-architecture)
deb=$(ls "$work"/rig_*_"$arch".deb 2>/dev/null) || fail "no rig_*_$arch.deb in $(ls "$work")"
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"

# Control fields: the dependencies come from dpkg-shlibdeps, so they name the libraries the
# binaries link (OpenCV, OpenEXR, FFmpeg, libusb...) plus adduser for postinst.
[ "$(dpkg-deb -f "$deb" Package)" = rig ] || fail "package name is not rig"
[ "$(dpkg-deb -f "$deb" Architecture)" = "$arch" ] || fail "architecture is not $arch"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for needed in adduser libc6 libstdc++6 libopencv-core libopenexr libavcodec libusb-1.0-0; do
  echo "$depends" | grep -q "$needed" || fail "Depends lacks $needed"
done

# The arm64 package's hand-written list must name the same packages as the generated one.
generated=$(echo "$depends" | tr ',' '\n' | sed 's/(.*)//; s/ //g' | grep -v '^adduser$' | sort -u)
written=$(grep -v '^#' "$source/packaging/arm64-depends.txt" | sed 's/(.*)//; s/ //g' | sort -u)
if [ "$generated" != "$written" ]; then
  echo "generated: $generated" >&2
  echo "packaging/arm64-depends.txt: $written" >&2
  fail "packaging/arm64-depends.txt does not name the packages dpkg-shlibdeps found"
fi

mkdir "$work/control" "$work/root"
dpkg-deb -e "$deb" "$work/control"
for script in postinst prerm postrm; do
  [ -x "$work/control/$script" ] || fail "maintainer script $script missing or not executable"
  cmp -s "$work/control/$script" "$source/packaging/$script" || fail "$script differs from packaging/"
done
dpkg-deb -x "$deb" "$work/root"
root=$work/root

expect_file() {
  [ -f "$root$1" ] || fail "$1 is not in the package"
}
expect_same() {
  expect_file "$1"
  cmp -s "$root$1" "$2" || fail "$1 differs from $2"
}
expect_file /usr/bin/rig
[ -x "$root/usr/bin/rig" ] || fail "/usr/bin/rig is not executable"
# Every model in models/ (the ones cmake/ShippedModels.cmake names: configure fails otherwise).
for model in "$source"/models/*.rnm; do
  expect_same "/usr/share/rig/models/$(basename "$model")" "$model"
done
expect_same /usr/lib/udev/rules.d/60-rig.rules "$source/packaging/60-rig.rules"
# Both Gear 360 USB IDs, as drivers/gear360/protocol.h has them.
protocol=$source/drivers/gear360/protocol.h
rules=$root/usr/lib/udev/rules.d/60-rig.rules
vendor=$(sed -n 's/.*kVendorId = 0x\([0-9a-f]*\);.*/\1/p' "$protocol")
products=$(sed -n 's/.*k[A-Za-z0-9]*ProductId = 0x\([0-9a-f]*\);.*/\1/p' "$protocol")
if [ -z "$vendor" ] || [ "$(echo "$products" | wc -l)" -lt 2 ]; then
  fail "no USB IDs found in $protocol"
fi
for product in $products; do
  grep -q "ATTR{idVendor}==\"$vendor\", ATTR{idProduct}==\"$product\"" "$rules" ||
    fail "udev rules lack $vendor:$product"
done
grep -q 'KERNEL=="gpiochip' "$rules" || fail "udev rules do not cover the GPIO chip"

# The packaged rig finds its model next to itself (<exe>/../share/rig/models) first.
"$root/usr/bin/rig" --help >/dev/null || fail "the packaged rig does not run"

if [ "$daemon" = no-daemon ]; then
  [ ! -e "$root/usr/bin/rigd" ] || fail "rigd is packaged although the build has no rigd target"
  echo "check_package: the build has no rigd target: daemon, unit and configuration not checked"
  exit 0
fi
for exe in rigd rigctl; do
  [ -x "$root/usr/bin/$exe" ] || fail "/usr/bin/$exe is not in the package"
done
expect_same /etc/rig/rigd.conf "$build/packaging/rigd.conf"
grep -qx /etc/rig/rigd.conf "$work/control/conffiles" || fail "/etc/rig/rigd.conf is not a conffile"
unit=/usr/lib/systemd/system/rigd.service
expect_same "$unit" "$source/packaging/rigd.service"
for line in Type=notify WatchdogSec= Restart=on-failure User=rigd StateDirectory=rig; do
  grep -q "^$line" "$root$unit" || fail "the unit lacks $line"
done

# systemd-analyze checks ExecStart against the running system's files, so it verifies a copy
# that points at the packaged binary; any message (e.g. an unknown key) is a failure.
if command -v systemd-analyze >/dev/null; then
  sed "s|/usr/bin/rigd|$root/usr/bin/rigd|" "$root$unit" >"$work/rigd.service"
  messages=$(systemd-analyze verify --man=no "$work/rigd.service" 2>&1) ||
    fail "systemd-analyze verify: $messages"
  [ -z "$messages" ] || fail "systemd-analyze verify: $messages"
  echo "systemd-analyze verify: clean; $(systemd-analyze security --offline=yes \
    "$work/rigd.service" 2>/dev/null | tail -n 1)"
else
  echo "check_package: no systemd-analyze here, unit not verified"
fi
echo "check_package: all checks passed"
