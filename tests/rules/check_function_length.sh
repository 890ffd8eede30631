#!/usr/bin/env bash
# The rule that no function outside bench/ and tests/ needs a scroll bar (#25): every C++
# function (its lambdas counted in it) is at most MAX lines, as Universal Ctags measures it from
# its first line to its closing brace. Every top-level folder with C++ sources is read but
# bench/, tests/ and build/. Prints each one over, longest first, and fails; fails too on a
# function whose end Ctags could not find (it could not be measured).
# Usage: check_function_length.sh ROOT MAX [SUFFIX]   (SUFFIX: also read files ending so)
set -euo pipefail
root=$1
max=$2
suffix=${3:-}
ctags --version 2>/dev/null | grep -q "Universal Ctags" ||
  { echo "check_function_length: Universal Ctags is not installed (scripts/bootstrap.sh installs universal-ctags)" >&2; exit 2; }
cd "$root"
dirs=()
for d in */; do
  d=${d%/}
  case "$d" in bench|tests|build|node_modules) continue ;; esac
  dirs+=("$d")
done
[ "${#dirs[@]}" -gt 0 ] || { echo "check_function_length: no source folders under $root" >&2; exit 2; }
langmap=()
[ -n "$suffix" ] && langmap=("--langmap=C++:+$suffix")
listing=$(ctags -R -x --languages=C++ "${langmap[@]}" --kinds-C++=f --fields=+ne \
            --_xformat='%{end} %{line} %N %F' "${dirs[@]}")
unmeasured=$(printf '%s\n' "$listing" | awk 'NF && $1 !~ /^[0-9]+$/ { print "  " $4 ":" $2 " " $3 }')
long=$(printf '%s\n' "$listing" |
        awk -v max="$max" '$1 ~ /^[0-9]+$/ && $1 - $2 + 1 > max { print $1 - $2 + 1, $4 ":" $2, $3 }' |
        sort -rn)
checked=$(printf '%s\n' "$listing" | awk 'NF' | wc -l)
status=0
if [ -n "$long" ]; then
  echo "check_function_length: functions over $max lines (split them at their stages):"
  printf '%s\n' "$long" | sed 's/^/  /'
  status=1
fi
if [ -n "$unmeasured" ]; then
  echo "check_function_length: functions whose end Ctags could not find (not measured):"
  printf '%s\n' "$unmeasured"
  status=1
fi
[ "$status" -eq 0 ] && echo "check_function_length: $checked functions, none over $max lines"
exit "$status"
