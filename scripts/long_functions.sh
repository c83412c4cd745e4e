#!/usr/bin/env bash
# Lists every function of the given folders (default: src apps python) longer than
# LIMIT lines (default 100), with its length, name and file, from universal
# ctags' start and end lines; exits 1 when there is one. The project's rule:
# no function over 100 lines.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=${LIMIT:-100}
folders=("$@")
[ ${#folders[@]} -eq 0 ] && folders=(src apps python)
long=$(ctags -x --languages=C++ --c++-kinds=f --fields=+ne -R --output-format=xref \
  --_xformat="%{line} %{end} %N %F" "${folders[@]}" |
  awk -v limit="$limit" '$2 != "" && $2 - $1 + 1 > limit { print $2 - $1 + 1, $3, $4 }')
if [ -n "$long" ]; then
  echo "functions over $limit lines:"
  echo "$long"
  exit 1
fi
echo "no function over $limit lines in ${folders[*]}"
