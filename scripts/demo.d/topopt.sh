#!/usr/bin/env bash
# Topology optimisation: the top88 MBB half-beam preset and the bundled problems (bracket,
# two-load-case bridge); each writes density.png, outline.svg/.dxf, result.json and a report.
set -euo pipefail
bin=$1; out=$2
mkdir -p "$out/topopt"
"$bin" topopt --quiet --preset mbb --nelx 60 --nely 20 --volfrac 0.5 --penal 3 --rmin 1.5 \
  --filter sensitivity --report "$out/topopt/mbb.report.json" -o "$out/topopt/mbb"
for f in examples/topopt/*.json; do
  name=$(basename "$f" .json)
  "$bin" topopt --quiet "$f" --report "$out/topopt/$name.report.json" -o "$out/topopt/$name"
done
