#!/usr/bin/env bash
# Run every rostest of test/integration (or those whose name matches $1) one after the other.
# Fails when any fails, and when no test ran at all.
set -uo pipefail
cd "$(dirname "$0")/.."
pattern="${1:-}"
shopt -s nullglob
files=(test/integration/*.test)
ran=0; failed=()
for f in "${files[@]}"; do
  name="$(basename "$f")"
  if [ -n "$pattern" ] && [[ "$name" != *"$pattern"* ]]; then continue; fi
  echo "=== rostest $name"
  log="$(mktemp)"
  start=$(date +%s)
  rostest --text hri_assembly_task "$name" 2>&1 | tee "$log" | grep -E "^\[ROSUNIT\]|^\[ROSTEST\]|RESULT|TESTS:|ERRORS:|FAILURES:|FAIL|Error|error:|Traceback" | grep -v "^\s*$" | head -60
  rc=${PIPESTATUS[0]}
  n=$(sed -n 's/^ \* TESTS: \([0-9]*\)$/\1/p' "$log" | tail -1)
  echo "--- $name: exit $rc, ${n:-0} tests, $(( $(date +%s) - start )) s"
  # rostest can exit 0 on a failed test case: read its summary too.
  if grep -q "^ \* RESULT: FAIL" "$log"; then rc=1; fi
  if [ "$rc" -ne 0 ] || [ -z "$n" ] || [ "$n" -eq 0 ]; then
    failed+=("$name"); echo "----- full output of $name:"; tail -150 "$log"
  else
    ran=$((ran + n))
  fi
  rm -f "$log"
done
if [ ${#failed[@]} -gt 0 ]; then echo "rostest: FAILED: ${failed[*]}"; exit 1; fi
if [ "$ran" -eq 0 ]; then echo "rostest: no tests ran"; exit 1; fi
echo "rostest: all passed ($ran tests)"
