#!/usr/bin/env bash
# Runs every rostest in test/rostest, each with its own master; exits non-zero if any fails
# (unlike `catkin_make run_tests`, which exits 0 whatever the results). Not `rostest --text`:
# with it rostest exits 0 even when a test fails. A test whose comment opens with
# "requires: pkg ..." (recovery_amcl.test, localizer_amcl.test) runs only where `rospack find`
# finds those packages; elsewhere it is reported SKIPPED with the reason, and counted.
set -u
cd "$(dirname "$0")/.."
failed=() skipped=() passed=0
for t in test/rostest/*.test; do
  [ -e "$t" ] || continue
  name="$(basename "$t" .test)"
  missing=()
  for p in $(sed -n 's/.*requires:\s*//p' "$t" | head -1); do
    rospack find "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "== SKIPPED $t: \`rospack find\` does not find ${missing[*]} (Noetic: rosdep install --from-paths . -y)"
    skipped+=("$t (no ${missing[*]})")
    continue
  fi
  echo "== rostest $t"
  if rostest kidnap_recovery "$(basename "$t")"; then
    passed=$((passed + 1))
  else
    failed+=("$t")
    # The test node's own output (assertion messages) is in its result XML.
    find "${ROS_HOME:-$HOME/.ros}/test_results/kidnap_recovery" -name "*${name}*.xml" \
      -newer "$t" -exec sed -e 's/&#10;/\n/g' {} \; 2>/dev/null | tail -60
  fi
done
echo "rostest: ${passed} passed, ${#failed[@]} failed, ${#skipped[@]} skipped"
for s in "${skipped[@]}"; do echo "rostest: SKIPPED: $s"; done
if [ ${#failed[@]} -gt 0 ]; then
  echo "rostest: FAILED: ${failed[*]}" >&2
  exit 1
fi
