#!/usr/bin/env bash
# Long fuzz runs (issue 19): every libFuzzer target for SECONDS (default 600, >= 10 min each; not
# part of `make test` or `make bench`), seeded with tests/fuzz/seeds, the examples and the hostile
# corpus tests/core/corpus (its inputs sorted to the target that reads them). Prints per target
# the executions and peak memory; crashes land in build-fuzz/artifacts/ and belong in the corpus.
# usage: make fuzz && bash bench/fuzz_long.sh [SECONDS] [TARGET...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
shift || true
corpus=$root/tests/core/corpus
seeds=$root/build-fuzz/hostile-seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{stl,obj,3mf,amf,json,phn,scene,gcode,ini,design,inputs}
# fuzz_inputs reads one byte first: 0 nest, 1 topopt, 2 shelf (see tests/fuzz/fuzz_inputs.cpp).
prefixed() { { printf "$1"; cat "$2"; } >"$seeds/inputs/$3_$(basename "$2")"; }
for f in "$corpus"/commands/nest/*.json; do prefixed '\0' "$f" nest; done
for f in "$corpus"/commands/topopt/*.json "$corpus"/inputs/topopt_*.json; do prefixed '\1' "$f" topopt; done
for f in "$corpus"/commands/shelf/*.json; do prefixed '\2' "$f" shelf; done
cp "$corpus"/commands/furniture/*.json "$seeds/design/"
cp "$corpus"/commands/mechanism/*.json "$seeds/scene/"
cp "$corpus"/commands/mechanism/*.phn "$seeds/phn/"
find "$corpus" -name '*.stl' -exec cp {} "$seeds/stl/" \;
find "$corpus" -name '*.3mf' -size -200k -exec cp {} "$seeds/3mf/" \;
find "$corpus" -name '*.amf' -size -200k -exec cp {} "$seeds/amf/" \;
find "$corpus" -name '*.gcode' -exec cp {} "$seeds/gcode/" \;
find "$corpus" -name '*.ini' -size -20k -exec cp {} "$seeds/ini/" \;
find "$corpus" -maxdepth 1 -name '*.json' -exec cp {} "$seeds/json/" \;
FUZZ_EXTRA_SEEDS=$seeds exec bash "$root/tests/fuzz/run.sh" "$seconds" "$@"
