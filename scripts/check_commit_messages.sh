#!/usr/bin/env bash
# Checks every commit since BASE (default fdb4789, the last commit before the
# convention) but merges against the project's message convention, Mesa's
# and the kernel's: a subject of at most 72 characters prefixed with the
# area ("shade: ..."), then a blank line before the body. Lists the
# offenders and exits 1; exits 77 (skipped) outside a git checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-fdb4789}
git rev-parse --verify -q "$base^{commit}" >/dev/null 2>&1 || exit 77
bad=0
for commit in $(git rev-list --no-merges "$base..HEAD"); do
  subject=$(git log -1 --format=%s "$commit")
  second=$(git log -1 --format=%B "$commit" | sed -n 2p)
  problem=""
  [ ${#subject} -gt 72 ] && problem="subject over 72 characters"
  [[ "$subject" =~ ^[a-z0-9_./,\ -]+:\ [^\ ] ]] || problem="no 'area: ' prefix"
  [ -n "$second" ] && problem="no blank line after the subject"
  if [ -n "$problem" ]; then
    echo "${commit:0:10} $problem: $subject"
    bad=1
  fi
done
[ $bad -eq 0 ] && echo "every commit since $base follows the convention"
exit $bad
