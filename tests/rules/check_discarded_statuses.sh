#!/usr/bin/env bash
# The rule that the link, the onboard loop and the robot's side of the bus drop no status
# silently (#25): a `(void)` cast, a `static_cast<void>` or a `std::ignore =` there throws a
# result away, so each one says why on its line or in the comment just above (`discarded: ...`),
# and a write, publish or send is never thrown away at all.
# Usage: check_discarded_statuses.sh ROOT [SUFFIX]   (SUFFIX: also read files ending so)
set -euo pipefail
root=$1
suffix=${2:-}
cd "$root"
mapfile -t files < <(
  {
    find robot_link/src robot_link/include onboard/src onboard/include app/onboard -type f \
      \( -name '*.cpp' -o -name '*.hpp' ${suffix:+-o -name "*$suffix"} \) 2>/dev/null
    ls hardware/src/modbus_hardware.cpp 2>/dev/null
  } | sort)
[ "${#files[@]}" -gt 0 ] || { echo "check_discarded_statuses: no link or loop sources under $root" >&2; exit 2; }
# `reason`: the comment lines just above this line say "discarded:" and why.
bad=$(awk '
  FNR == 1 { reason = 0 }
  /^[ \t]*\/\// { if ($0 ~ /discarded: *[^ ]/) reason = 1; next }
  /\(void\)|static_cast<void>|std::ignore *=/ {
    if ($0 ~ /(\(void\)|static_cast<void>\(|std::ignore *=)[^;]*(dds_write[a-z_]*|[Pp]ublish[A-Za-z]*|[a-z_]*[Ww]rite[A-Za-z]*|[Ss]end[A-Za-z]*)[ ]*\(/) {
      printf "%s:%d: a write, publish or send is discarded: check its status\n", FILENAME, FNR
    } else if ($0 !~ /\/\/ *discarded: *[^ ]/ && !reason) {
      printf "%s:%d: a result is discarded without a reason (a comment \"discarded: why\" on the line or just above)\n", FILENAME, FNR
    }
  }
  { reason = 0 }' "${files[@]}")
if [ -n "$bad" ]; then
  printf '%s\n' "$bad"
  exit 1
fi
echo "check_discarded_statuses: ${#files[@]} files, every discarded result says why"
