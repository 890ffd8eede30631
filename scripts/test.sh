#!/usr/bin/env bash
# Sets up, builds and runs every test of APSCR on Debian 12:
#   1. installs the Debian packages (scripts/bootstrap.sh; asks for sudo when not root),
#   2. builds the full project with warnings as errors and runs all tests (GUI tests under
#      Xvfb when there is no display),
#   3. builds the Debian packages and runs the programs from them, unpacked in a scratch root,
#   4. builds the onboard libraries with address and undefined-behaviour sanitizers and runs
#      their unit and integration tests,
#   5. builds the libFuzzer targets (clang) and runs each for a bounded time.
# Usage: scripts/test.sh [--quick]   (--quick: skip the sanitizer and fuzz builds)
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache: paths under this folder hash as relative ones and the working directory is not hashed,
# so a clone in another folder (CI's) hits what a build here compiled.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
start=$(date +%s)
scripts/bootstrap.sh

jobs=$(nproc)
echo "== build (preset ci: onboard + station, -Werror)"
cmake --preset ci
cmake --build --preset ci -j "$jobs"
echo "== tests (preset ci)"
ctest --preset ci -j "$jobs" --timeout 180
echo "== packages (scripts/package.sh), unpacked in a scratch root and run from there"
scripts/package.sh --output build/packages
tests/packaging/package_test.sh build/packages

if [ "${1:-}" != "--quick" ]; then
  echo "== build (preset asan: onboard libraries, address + undefined sanitizers)"
  cmake --preset asan
  cmake --build --preset asan -j "$jobs"
  echo "== tests (preset asan: unit and integration)"
  # Left out here, each run in the ci preset:
  # - the robot at real time on its I/O board with a Kinect's frames registered and tracked (a
  #   sanitizer build of all that starves the control loop of two cores and the board's
  #   watchdog trips); the Kinect backend's own tests run here;
  # - the depth-3 exhaustive interleavings (161 s under the sanitizers; the same search under
  #   confirm-each-move, to the first cut, runs here) and the two 60 m localization runs (55 s
  #   each; shorter runs of the same code run here): the same code paths, a quarter of this
  #   phase's test time.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan -L 'unit|integration' \
      -E 'AKinectThroughLibfreenect|NoInvariantBreaksInAnyInterleavingUpToDepth3|LocalizationRun\.(OnAFloorTilting|SixtyMetresAlongTheFence)' \
      -j "$jobs" --output-on-failure --timeout 180
  echo "== fuzz (preset fuzz: clang, libFuzzer, address + undefined; each target for a bounded time)"
  cmake --preset fuzz
  cmake --build --preset fuzz -j "$jobs"
  ctest --preset fuzz -j "$jobs" --timeout 180
fi
echo "== all tests passed in $(( $(date +%s) - start )) s"
