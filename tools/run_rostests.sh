#!/usr/bin/env bash
# Runs every rostest in test/rostest, each with its own master; exits non-zero if any fails
# (unlike `catkin_make run_tests`, which exits 0 whatever the results).
set -u
cd "$(dirname "$0")/.."
failed=()
for t in test/rostest/*.test; do
  [ -e "$t" ] || continue
  echo "== rostest $t"
  if ! rostest --text kidnap_recovery "$(basename "$t")"; then failed+=("$t"); fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "rostest: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "rostest: all passed"
