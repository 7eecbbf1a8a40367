#!/usr/bin/env bash
# Furniture (thesis 2.2): the README bookshelf and the curved coffee table with a small budget,
# plus `nest` on one shared strip-packing instance. Writes under "$out"/furniture/.
set -euo pipefail
bin=$1; out=$2
mkdir -p "$out/furniture"
"$bin" furniture examples/furniture/bookshelf.json -o "$out/furniture/bookshelf" --board 1220x2440 --thickness 18 \
    --resolution 2 --rounds 1 --explorations 2 --suggestions 2 --quiet
"$bin" furniture examples/furniture/coffee_table.json -o "$out/furniture/coffee_table" \
    --resolution 2 --rounds 1 --explorations 2 --suggestions 2 --kerf 0.2 --quiet
data=${FABSYNTH_SHARED_DATA:-../shared/data}
if [ -f "$data/nesting/hopper_n1a.json" ]; then
    "$bin" nest "$data/nesting/hopper_n1a.json" -o "$out/furniture/hopper_n1a.json" --svg "$out/furniture/hopper_n1a.svg" \
        --seconds 5 --quiet
fi
