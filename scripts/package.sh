#!/usr/bin/env bash
# Builds APSCR's Debian packages from the ci preset's build (built first when it is not):
#   apscr-common   resources: plant, maps, cameras, cutting tables, DDS and robot configurations
#   apscr-onboard  apscr-onboard, apscr-io-sim, the robot's systemd unit (never enabled by itself)
#   apscr-station  apscr-station with its desktop entry and icon
#   apscr-tools    the command line, apscr
# Usage: scripts/package.sh [--output DIR]   (default DIR: build/packages)
# Examples:
#   scripts/package.sh
#   scripts/package.sh --output /tmp/apscr-debs && sudo apt install /tmp/apscr-debs/apscr-*.deb
set -euo pipefail
cd "$(dirname "$0")/.."
output=build/packages
while [ $# -gt 0 ]; do
  case "$1" in
    --output) [ $# -ge 2 ] || { echo "package.sh: --output needs a folder" >&2; exit 2; }
              output=$2; shift 2 ;;
    --output=*) output=${1#--output=}; shift ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "package.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
command -v cmake >/dev/null && command -v dpkg-shlibdeps >/dev/null || scripts/bootstrap.sh
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$(nproc)"
mkdir -p "$output"
output=$(cd "$output" && pwd)
# CPack's staging stays in the build tree; only the packages land in the output folder.
(cd build/ci && cpack --config CPackConfig.cmake -B "$PWD/_packages" >/dev/null)
rm -f "$output"/apscr-*.deb
mv build/ci/_packages/apscr-*.deb "$output"/
echo "package.sh: built in $output:"
ls -1 "$output"/apscr-*.deb | sed 's/^/  /'
