#!/usr/bin/env bash
# Sets up, builds and runs every test of APSCR on Debian 12:
#   1. installs the Debian packages (scripts/bootstrap.sh; asks for sudo when not root),
#   2. builds the full project with warnings as errors and runs its GUI (under Xvfb when there
#      is no display), bench and rule tests, and the tests the sanitizer stage does not run,
#   3. builds the Debian packages and runs the programs from them, unpacked in a scratch root,
#   4. builds the Qt-free code with address and undefined-behaviour sanitizers and runs its
#      unit and integration tests (here only: each runs once, not twice),
#   5. builds the libFuzzer targets (clang) and runs each for a bounded time.
# Usage: scripts/test.sh [--quick]   (--quick: skip the sanitizer and fuzz builds; their unit
#                                     and integration tests then run in step 2)
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache: paths under this folder hash as relative ones and the working directory is not hashed,
# so a clone in another folder (CI's) hits what a build here compiled.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
start=$(date +%s)
scripts/bootstrap.sh

jobs=$(nproc)
quick=0
[ "${1:-}" = "--quick" ] && quick=1
echo "== build (preset ci: onboard + station, -Werror)"
# The unit and integration tests run here only when the sanitizer phase does not run them: here,
# the programs it does not run and the cases it leaves out (tests/CMakeLists.txt: PLAIN_ONLY,
# PLAIN_ONLY_CASES).
if [ "$quick" = 1 ]; then sanitized=ON; else sanitized=OFF; fi
cmake --preset ci -DAPSCR_SANITIZER_STAGE_TESTS=$sanitized
cmake --build --preset ci -j "$jobs"
# The station's window tests first, on a machine left to them: they wait on its refreshes (a
# review test's fixed wait once missed one beside the background build below).
echo "== tests (preset ci): the station's window"
ctest --preset ci -L gui -j "$jobs" --timeout 180
if [ "$quick" = 0 ]; then
  # The sanitizer build runs beside the other ci tests and the packages, at the lowest priority, on
  # the CPU they leave idle: two niced compilers slow a CPU-bound test by about 2 % (18.46 s
  # against 18.06 s alone). Its own process group, stopped if this script ends first.
  echo "== build (preset asan), in the background at nice 19 while the ci tests run"
  setsid nice -n 19 bash -c 'cmake --preset asan && cmake --build --preset asan -j "$1"' _ "$jobs" \
    > build/asan-build.log 2>&1 &
  asan_build=$!
  trap 'kill -- -"$asan_build" 2>/dev/null || true' EXIT
fi
echo "== tests (preset ci): the rest"
ctest --preset ci -LE gui -j "$jobs" --timeout 180
echo "== packages (scripts/package.sh), unpacked in a scratch root and run from there"
scripts/package.sh --output build/packages
tests/packaging/package_test.sh build/packages

if [ "$quick" = 0 ]; then
  echo "== build (preset asan: the Qt-free code, address + undefined sanitizers): its output"
  built=0
  wait "$asan_build" || built=$?
  trap - EXIT
  cat build/asan-build.log
  [ "$built" = 0 ] || { echo "the asan build failed ($built)"; exit 1; }
  echo "== tests (preset asan: unit and integration)"
  # Left out here, each run in the ci preset:
  # - the robot at real time on its I/O board with a Kinect's frames registered and tracked (a
  #   sanitizer build of all that starves the control loop of two cores and the board's
  #   watchdog trips); the Kinect backend's own tests run here (PLAIN_ONLY_CASES in
  #   tests/CMakeLists.txt);
  # - not even built here (PLAIN_ONLY):
  #   - the exhaustive interleavings (a search of the controller's states: 161 s at depth 3
  #     under the sanitizers; the behaviors' own unit tests run here) and the two 60 m
  #     localization runs (55 s each; shorter runs of the same code run here);
  #   - the command line's own suites (RecordCli, LinkCli, LocalizeCli, CalibrateCli: 100 s of
  #     this phase's test time), whose sources are compiled plain here: what they drive runs
  #     instrumented in its own tests here (the recorder in Recording.*, the station's, MCAP in
  #     recording_test and fuzz_mcap, the link in Link.* and OnboardProcess.*, the
  #     localization in IrLocalization.* and Calibration.*).
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan -L 'unit|integration' -j "$jobs" --output-on-failure --timeout 180
  echo "== fuzz (preset fuzz: clang, libFuzzer, address + undefined; each target for a bounded time)"
  # (Built after the sanitizer tests, not beside them: beside them it cost those tests as much
  # time as it saved, 306 s against 233 s in two cold runs at 00:29 and 00:57 on 2026-12-25.)
  cmake --preset fuzz
  cmake --build --preset fuzz -j "$jobs"
  ctest --preset fuzz -j "$jobs" --timeout 180
fi
echo "== all tests passed in $(( $(date +%s) - start )) s"
