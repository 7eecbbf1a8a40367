#!/usr/bin/env bash
# Shelf synthesis (thesis ch. 3) on every bundled example, three variations of the window wall,
# and one topology-keeping edit of the books shelf.
set -euo pipefail
bin=$1; out=$2
mkdir -p "$out/shelf"
for f in examples/shelf/*.json; do
  name=$(basename "$f" .json)
  "$bin" shelf "$f" -o "$out/shelf/$name" --quiet
done
"$bin" shelf examples/shelf/window_wall.json -o "$out/shelf/window_wall_variations" --variations 3 --seed 1 --quiet
"$bin" shelf-edit "$out/shelf/books_three_levels/shelf.json" --move 0.length=150 --move 2.x=-60 \
  -o "$out/shelf/books_three_levels/edited.json" --png "$out/shelf/books_three_levels/edited.png"
