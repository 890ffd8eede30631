#!/usr/bin/env bash
# Sets up, builds and runs the APSCR demo: the simulated robot (apscr-onboard --sim) and the
# operator station window, on the loopback DDS link. Closing the window ends both.
# Usage: scripts/demo.sh [station options...]   e.g. scripts/demo.sh --quit-after 20
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache: paths under this folder hash as relative ones and the working directory is not hashed,
# so a clone in another folder (CI's) hits what a build here compiled.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
scripts/bootstrap.sh
# The ci preset's build, shared with scripts/test.sh: whichever runs first builds what the other
# needs, and the demo builds only its two programs.
cmake --preset ci
cmake --build --preset ci -j "$(nproc)" --target apscr-onboard apscr-station
bin=build/ci/bin

# The ceiling camera through Aravis's in-process fake camera (no network), serving the
# simulator's frames: the demo runs the real camera library's stream and buffers.
"$bin/apscr-onboard" --sim --ceiling-camera aravis-fake &
onboard=$!
trap 'kill "$onboard" 2>/dev/null || true; wait "$onboard" 2>/dev/null || true' EXIT
if [ -n "${DISPLAY:-}" ]; then
  "$bin/apscr-station" "$@"
else
  echo "demo: no DISPLAY; running the station under Xvfb (pass --screenshot FILE --quit-after N to see it)"
  xvfb-run -a -s "-screen 0 1600x1000x24" "$bin/apscr-station" "$@"
fi
