#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Every scenario the repository ships validates (`pelletdem validate`: schema, plugin parameters,
# cross-field rules, the run plan), so no example is broken by a change to the format.
#   validate_shipped_scenarios.sh <pelletdem binary> <source dir>
set -uo pipefail
pelletdem=$1
src=$2
failed=0
count=0
for f in "$src"/scenarios/*.json "$src"/scenarios/paper/*.json "$src"/scenarios/impact/*.json \
  "$src"/scenarios/beds/*.json; do
  count=$((count + 1))
  if ! out=$("$pelletdem" validate "$f" 2>&1); then
    echo "FAILED: $f: $out"
    failed=$((failed + 1))
  fi
done
echo "$count scenarios, $failed refused"
[[ $count -gt 40 && $failed -eq 0 ]]
