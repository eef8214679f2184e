#!/usr/bin/env bash
# Run every rostest of test/integration (or those whose name matches $1) one after the other.
# Fails when any fails, and when no test ran at all. rostest's own summary (from the test nodes'
# XML results) decides: its exit code, its RESULT line and its test count must all agree.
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
  rostest hri_assembly_task "$name" > "$log" 2>&1
  rc=$?
  summary="$(awk '/^SUMMARY/{buf=""} {buf=buf $0 "\n"} END{printf "%s", buf}' "$log" | sed 's/\x1b\[[0-9;]*m//g')"
  n=$(printf '%s' "$summary" | sed -n 's/^ \* TESTS: \([0-9]*\)$/\1/p' | tail -1)
  result=$(printf '%s' "$summary" | sed -n 's/^ \* RESULT: \([A-Z]*\).*$/\1/p' | tail -1)
  echo "--- $name: exit $rc, result ${result:-none}, ${n:-0} tests, $(( $(date +%s) - start )) s"
  if [ "$rc" -ne 0 ] || [ "$result" != "SUCCESS" ] || [ -z "$n" ] || [ "$n" -eq 0 ]; then
    failed+=("$name"); echo "----- output of $name (last 200 lines):"; tail -200 "$log"
  else
    ran=$((ran + n))
  fi
  rm -f "$log"
done
if [ ${#failed[@]} -gt 0 ]; then echo "rostest: FAILED: ${failed[*]}"; exit 1; fi
if [ "$ran" -eq 0 ]; then echo "rostest: no tests ran"; exit 1; fi
echo "rostest: all passed ($ran tests)"
