#!/usr/bin/env bash
# Runs every rostest in test/rostest, each with its own master; exits non-zero if any fails
# (unlike `catkin_make run_tests`, which exits 0 whatever the results). Not `rostest --text`:
# with it rostest exits 0 even when a test fails.
set -u
cd "$(dirname "$0")/.."
failed=()
for t in test/rostest/*.test; do
  [ -e "$t" ] || continue
  name="$(basename "$t" .test)"
  echo "== rostest $t"
  if ! rostest kidnap_recovery "$(basename "$t")"; then
    failed+=("$t")
    # The test node's own output (assertion messages) is in its result XML.
    find "${ROS_HOME:-$HOME/.ros}/test_results/kidnap_recovery" -name "*${name}*.xml" \
      -newer "$t" -exec sed -e 's/&#10;/\n/g' {} \; 2>/dev/null | tail -60
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "rostest: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "rostest: all passed"
