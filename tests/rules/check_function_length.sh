#!/usr/bin/env bash
# The rule that no function outside bench/ and tests/ needs a scroll bar (#25): every C++
# function (its lambdas counted in it) is at most MAX lines, as Universal Ctags measures it from
# its first line to its closing brace. Prints each one over, longest first, and fails.
# Usage: check_function_length.sh ROOT MAX [SUFFIX]   (SUFFIX: also read files ending so)
set -euo pipefail
root=$1
max=$2
suffix=${3:-}
command -v ctags >/dev/null || { echo "check_function_length: ctags is not installed (scripts/bootstrap.sh installs universal-ctags)" >&2; exit 2; }
cd "$root"
dirs=()
for d in app core behaviors cameras hardware localization onboard recording robot_link sim widgets; do
  [ -d "$d" ] && dirs+=("$d")
done
[ "${#dirs[@]}" -gt 0 ] || { echo "check_function_length: no source folders under $root" >&2; exit 2; }
langmap=()
[ -n "$suffix" ] && langmap=("--langmap=C++:+$suffix")
long=$(ctags -R -x --languages=C++ "${langmap[@]}" --kinds-C++=f --fields=+ne \
          --_xformat='%{end} %{line} %N %F' "${dirs[@]}" |
        awk -v max="$max" '$1 != "" && $1 - $2 + 1 > max { print $1 - $2 + 1, $4 ":" $2, $3 }' |
        sort -rn)
checked=$(ctags -R -x --languages=C++ "${langmap[@]}" --kinds-C++=f "${dirs[@]}" | wc -l)
if [ -n "$long" ]; then
  echo "check_function_length: functions over $max lines (split them at their stages):"
  printf '%s\n' "$long" | sed 's/^/  /'
  exit 1
fi
echo "check_function_length: $checked functions, none over $max lines"
