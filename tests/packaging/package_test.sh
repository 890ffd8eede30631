#!/usr/bin/env bash
# The Debian packages (scripts/package.sh): each has its files and its dependencies, and the
# programs run from a scratch root where the four are unpacked, finding their resources there
# (not in the source tree): apscr --version, a dry run of a strip, the onboard simulator for a
# few seconds (on loopback, a DDS domain of its own).
# Usage: package_test.sh DIR   (the folder scripts/package.sh wrote)
set -euo pipefail
dir=$1
fail() { echo "package_test: $*" >&2; exit 1; }
version=$(sed -n 's/^project(APSCR VERSION \([0-9.]*\).*/\1/p' "$(dirname "$0")/../../CMakeLists.txt")
[ -n "$version" ] || fail "the project's version was not found in CMakeLists.txt"
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT

deb() { ls "$dir/$1"_"$version"_*.deb 2>/dev/null | head -1; }
for p in apscr-common apscr-onboard apscr-station apscr-tools; do
  f=$(deb "$p")
  [ -n "$f" ] || fail "$p $version: no package in $dir"
  [ "$(dpkg-deb -f "$f" Package)" = "$p" ] || fail "$f: its Package field is not $p"
done
has() {  # has PACKAGE PATH: the package holds the file
  dpkg-deb -c "$(deb "$1")" | awk '{print $6}' | grep -qx "./$2" || fail "$1 does not hold /$2"
}
has apscr-common usr/share/apscr/resources/dds/loopback.xml
has apscr-common usr/share/apscr/resources/robot/example_robot.yaml
has apscr-onboard usr/bin/apscr-onboard
has apscr-onboard usr/bin/apscr-io-sim
has apscr-onboard usr/lib/systemd/system/apscr-onboard.service
has apscr-station usr/bin/apscr-station
has apscr-station usr/share/applications/apscr-station.desktop
has apscr-station usr/share/icons/hicolor/scalable/apps/apscr-station.svg
has apscr-tools usr/bin/apscr
depends() { dpkg-deb -f "$(deb "$1")" Depends; }
for p in apscr-onboard apscr-station apscr-tools; do
  depends "$p" | grep -q "apscr-common (= $version)" || fail "$p does not depend on apscr-common $version"
  ! depends "$p" | grep -q -- "-dev\b" || fail "$p depends on a development package: $(depends "$p")"
done
depends apscr-tools | grep -q "apscr-onboard (= $version)" ||
  fail "apscr-tools does not depend on apscr-onboard, which apscr dry-run runs: $(depends apscr-tools)"
depends apscr-onboard | grep -q "libddsc0debian" || fail "apscr-onboard's dependencies miss Cyclone DDS: $(depends apscr-onboard)"
depends apscr-onboard | grep -q "libmodbus5" || fail "apscr-onboard's dependencies miss libmodbus: $(depends apscr-onboard)"
depends apscr-station | grep -q "libqt5widgets5" || fail "apscr-station's dependencies miss Qt: $(depends apscr-station)"

for p in apscr-common apscr-onboard apscr-station apscr-tools; do dpkg-deb -x "$(deb "$p")" "$root"; done
unit="$root/usr/lib/systemd/system/apscr-onboard.service"
grep -qx "ExecStart=/usr/bin/apscr-onboard --config /etc/apscr/robot.yaml \$APSCR_ONBOARD_ARGS" "$unit" ||
  fail "the packaged unit does not start /usr/bin/apscr-onboard: $(grep ExecStart "$unit")"
grep -qx "Restart=no" "$unit" || fail "the packaged unit may restart the robot by itself"
if command -v desktop-file-validate >/dev/null; then
  out=$(desktop-file-validate "$root/usr/share/applications/apscr-station.desktop" 2>&1) ||
    fail "desktop-file-validate: $out"
else
  fail "desktop-file-validate is not installed (scripts/bootstrap.sh installs desktop-file-utils)"
fi

bin=$root/usr/bin
out=$("$bin/apscr" --version) || fail "apscr --version failed"
[ "$out" = "apscr $version" ] || fail "apscr --version printed '$out', not 'apscr $version'"
# The installed programs read the installed resources.
"$bin/apscr-io-sim" --help | grep -q -- "--register-map TEXT=$root/usr/share/apscr/resources/hardware/io_board_v1.yaml" ||
  fail "apscr-io-sim does not take its register map from the unpacked package"
unset CYCLONEDDS_URI
domain=$(( 150 + $$ % 60 ))
summary=$("$bin/apscr" dry-run --time-scale 1000 --domain "$domain" 2>"$root/dry-run.log") ||
  fail "apscr dry-run failed: $(tail -5 "$root/dry-run.log")"
for key in '"completed":true' '"status":"finished"' '"violations":[]'; do
  printf '%s' "$summary" | grep -qF "$key" || fail "apscr dry-run: $key not in its summary: ${summary:0:400}"
done
log=$("$bin/apscr-onboard" --sim --duration 3 --domain "$domain" 2>&1) ||
  fail "apscr-onboard --sim failed: $(printf '%s' "$log" | tail -5)"
printf '%s' "$log" | grep -qF "config $root/usr/share/apscr/resources/dds/loopback.xml (default)" ||
  fail "apscr-onboard did not take the unpacked loopback configuration: $(printf '%s' "$log" | grep -m1 'DDS domain')"
printf '%s' "$log" | grep -q "stopped after [0-9]* ticks" || fail "apscr-onboard --sim did not run its loop"
echo "package_test: 4 packages of $version unpacked in a scratch root; apscr, a dry run and the onboard simulator ran from it"
