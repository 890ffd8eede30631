#!/usr/bin/env bash
# Installs every Debian 12 package APSCR needs to build, test and run.
# Idempotent: when everything is present it says so and installs nothing.
# Usage: scripts/bootstrap.sh [--check]   (--check: only list what is missing, exit 1 if any)
set -euo pipefail

packages=(
  # toolchain and build
  build-essential cmake ninja-build ccache pkg-config git clang clang-format libclang-rt-14-dev
  # libraries
  qtbase5-dev libqt5opengl5-dev libqt5svg5-dev qtbase5-dev-tools libqt5gamepad5-dev
  libvtk9-dev libvtk9-qt-dev
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libzstd-dev libapriltag-dev
  cyclonedds-dev cyclonedds-tools
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth x11-utils imagemagick opencv-doc
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "bootstrap: all ${#packages[@]} packages are installed; nothing to do."
  exit 0
fi
if [ "${1:-}" = "--check" ]; then
  echo "bootstrap: missing: ${missing[*]}"
  exit 1
fi

echo "bootstrap: installing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "bootstrap: done."
