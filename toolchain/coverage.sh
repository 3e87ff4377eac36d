#!/usr/bin/env bash
# Branch and line coverage of the control path (firmware/, solver/, drivers/) from the
# host-coverage build after its tests ran (toolchain/test.sh runs it as its host-coverage stage).
# Throw branches and branches the compiler marks unreachable are excluded (the control path
# has no exceptions; the remaining throw edges come from inlined library code).
# Writes build/host-coverage/coverage/{summary.txt,summary.json,branches.txt,<folder>.txt} and fails if branch
# coverage of the three folders together is below TT_COVERAGE_BRANCH_MIN. The issue's goal is
# 90 %; measured 96.0 % since the field-level decoder, CAN, App and solver fault tests, so the
# default gate is 93 %, a ratchet that keeps that margin (the remainder with reasons: docs/cov.md).
# 81.8 % when the stage was added.
# Usage: toolchain/coverage.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/host-coverage}
min=${TT_COVERAGE_BRANCH_MIN:-93}
out="$build/coverage"
mkdir -p "$out"
common=(-r . "$build" -j "${TT_JOBS:-2}" --exclude-throw-branches --exclude-unreachable-branches
        --exclude '.*/host_tests/.*' --exclude '.*/tools/.*' --exclude '.*/board/.*')
for d in firmware solver drivers; do
  gcovr "${common[@]}" --filter "$d/" --txt "$out/$d.txt" --print-summary >"$out/$d.summary" 2>&1 || true
  echo "coverage $d: $(grep -E '^(lines|branches):' "$out/$d.summary" | tr '\n' ' ')"
done
# Per file: branches, covered, and the lines that still have an uncovered branch (the remainder
# that docs/cov.md explains).
gcovr "${common[@]}" --filter 'firmware/' --filter 'solver/' --filter 'drivers/' -b --txt "$out/branches.txt"
gcovr "${common[@]}" --filter 'firmware/' --filter 'solver/' --filter 'drivers/' \
  --txt "$out/summary.txt" --json-summary "$out/summary.json" --json-summary-pretty \
  --print-summary --fail-under-branch "$min" | tee "$out/total.summary"
