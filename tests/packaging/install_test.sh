#!/usr/bin/env bash
# The install: `cmake --install` into a fresh prefix puts the programs in bin/, the resources
# where they look for them (share/apscr/resources beside bin/), and a systemd unit that
# systemd-analyze accepts (Type=notify, the watchdog, never restarted by itself).
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
fail() { echo "install_test: $*" >&2; exit 1; }
for p in apscr-onboard apscr-io-sim apscr; do
  [ -x "$prefix/bin/$p" ] || fail "bin/$p is not installed"
done
[ -f "$prefix/share/apscr/resources/hardware/io_board_v1.yaml" ] || fail "the register map is not installed"
[ -f "$prefix/share/apscr/resources/dds/loopback.xml" ] || fail "the DDS configuration is not installed"
# The installed program finds the installed resources (not the source tree's).
"$prefix/bin/apscr-io-sim" --help | grep -q -- "--register-map TEXT=$prefix/share/apscr/resources/hardware/io_board_v1.yaml" ||
  fail "apscr-io-sim does not take its register map from the install"
unit="$prefix/lib/systemd/system/apscr-onboard.service"
[ -f "$unit" ] || fail "the systemd unit is not installed"
grep -qx "Type=notify" "$unit" || fail "the unit is not Type=notify"
grep -qx "Restart=no" "$unit" || fail "the unit may restart the robot by itself"
grep -q "^WatchdogSec=" "$unit" || fail "the unit sets no watchdog"
if command -v systemd-analyze >/dev/null 2>&1; then
  # Verified as installed, with the programs where this prefix put them.
  checked="$prefix/apscr-onboard.service"
  bindir=$(sed -n 's|^ExecStart=\(.*\)/apscr-onboard .*|\1|p' "$unit")
  sed "s|^ExecStart=$bindir/|ExecStart=$prefix/bin/|" "$unit" >"$checked"
  out=$(systemd-analyze verify "$checked" 2>&1) || fail "systemd-analyze verify: $out"
  [ -z "$out" ] || fail "systemd-analyze verify: $out"
fi
echo "install_test: installed and verified under $prefix"
