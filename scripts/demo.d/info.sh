#!/usr/bin/env bash
# Mesh information for every bundled mesh example.
set -euo pipefail
bin=$1; out=$2
mkdir -p "$out/info"
for f in examples/slice/*.stl; do "$bin" info "$f"; done > "$out/info/meshes.txt"
