#!/usr/bin/env bash
# The mechanism pipeline on every bundled example: 3D parts, layout pictures, reports.
set -euo pipefail
bin=$1; out=$2
mkdir -p "$out/mechanism"
for f in examples/mechanism/*.json examples/mechanism/*.phn; do
    name=$(basename "${f%.*}")_$(echo "${f##*.}")
    "$bin" mechanism "$f" -o "$out/mechanism/$name" --quiet
done
