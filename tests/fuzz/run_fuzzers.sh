#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs each libFuzzer target of a fuzz build for SECONDS, from a working copy of its seed corpus
# (tests/fuzz/corpus/<target>/, which stays small: only what a person adds). Findings land in
# <build>/fuzz-findings/<target>/; the script exits non-zero naming them.
# Usage: run_fuzzers.sh <fuzz build dir> [SECONDS] [TARGET...]
set -uo pipefail
build=$1
seconds=${2:-600}
shift 2 || shift $#
here=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(scenario packing_csv measured_curve checkpoint)
failed=()
for t in "${targets[@]}"; do
  work=$build/fuzz-corpus/$t findings=$build/fuzz-findings/$t
  mkdir -p "$work" "$findings"
  cp -n "$here/corpus/$t/"* "$work/" 2>/dev/null || true
  echo "fuzz: $t for ${seconds} s"
  # -rss_limit_mb bounds memory; -timeout flags inputs slower than 10 s; leaks are findings too.
  if ! "$build/bin/fuzz_$t" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
      -artifact_prefix="$findings/" -print_final_stats=1 >"$build/fuzz-$t.log" 2>&1; then
    failed+=("$t")
    echo "fuzz: $t FOUND A PROBLEM: $(grep -m1 -E 'ERROR|SUMMARY|Test unit written' "$build/fuzz-$t.log")"
    ls "$findings"
  else
    echo "fuzz: $t clean ($(grep -m1 -E 'stat::number_of_executed_units' "$build/fuzz-$t.log"))"
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz: findings in ${failed[*]}: copy each input into tests/fuzz/corpus/<target>/, fix, rerun" >&2
  exit 1
fi
