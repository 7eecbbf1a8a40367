#!/usr/bin/env bash
# Runs every pipeline on examples/ and writes the results under out/. Called by `make demo`.
set -euo pipefail
bin=${1:-build/fabsynth}
out=${2:-out}
mkdir -p "$out"
shopt -s nullglob
for d in scripts/demo.d/*.sh; do
  bash scripts/step.sh "demo $(basename "$d" .sh)" bash "$d" "$bin" "$out"
done
echo "demo outputs in $out/"
