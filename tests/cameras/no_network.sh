#!/usr/bin/env bash
# Aravis's fake camera must reach no network: the camera tests, traced, open no socket of any
# internet family (GigE Vision discovery would open a UDP socket and broadcast on every
# interface). Usage: no_network.sh ARAVIS_CAMERA_TEST_BINARY
set -euo pipefail
trace=$(mktemp)
trap 'rm -f "$trace"' EXIT
# LeakSanitizer cannot run under ptrace: off for the traced run only (the tests' own run, not
# traced, checks for leaks).
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
strace -f -qq -e trace=socket -o "$trace" "$1" > /dev/null
if grep -E 'AF_INET|AF_INET6|AF_PACKET' "$trace"; then
  echo "no_network: the Aravis camera tests opened a network socket (above)" >&2
  exit 1
fi
echo "no_network: $(grep -c socket "$trace" || true) socket calls, none of an internet family"
