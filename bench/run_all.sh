#!/usr/bin/env bash
# Runs every benchmark: the Google Benchmark binaries, then the side-by-side scripts.
set -euo pipefail
build=${1:-build}
for b in "$build"/bench/*_bench; do [ -x "$b" ] && "$b"; done
for s in bench/*.sh; do
    case $(basename "$s") in run_all.sh | fuzz_long.sh) continue ;; esac  # fuzz: make fuzz-long
    bash "$s" "$build/fabsynth"
done
