#!/usr/bin/env bash
# Runs every rostest in test/rostest, each with its own master; exits non-zero if any fails
# (unlike `catkin_make run_tests`, which exits 0 whatever the results). Not `rostest --text`:
# with it rostest exits 0 even when a test fails. A test whose comment opens with
# "requires: pkg ..." (recovery_amcl.test, localizer_amcl.test) runs only where `rospack find`
# finds those packages; elsewhere it is reported SKIPPED with the reason, and counted.
set -u
cd "$(dirname "$0")/.."
failed=() skipped=() passed=0
log="$(mktemp)" failures="$(mktemp)"
trap 'rm -f "$log" "$failures"' EXIT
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
  rostest kidnap_recovery "$(basename "$t")" 2>&1 | tee "$log"
  if [ "${PIPESTATUS[0]}" -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed+=("$t")
    # rostest's summary names each failing test case, its message on the next line
    grep -A1 -E '\]\[(FAILURE|ERROR)\]' "$log" | grep -v '^--$' | sed "s|^|${name}: |" \
      >> "$failures"
  fi
done
echo "rostest: ${passed} passed, ${#failed[@]} failed, ${#skipped[@]} skipped"
for s in "${skipped[@]}"; do echo "rostest: SKIPPED: $s"; done
if [ ${#failed[@]} -gt 0 ]; then
  cat "$failures" >&2  # again here, where a log's tail shows them
  echo "rostest: FAILED: ${failed[*]}" >&2
  exit 1
fi
