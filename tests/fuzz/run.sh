#!/usr/bin/env bash
# Runs each fuzz target in turn (one process: CPU is shared) for SECONDS (default 120), starting
# from tests/fuzz/seeds/<format>/ and a working corpus in build-fuzz/corpus/. Crashing inputs land
# in build-fuzz/artifacts/; keep them as tests/core/corpus/<what-it-guards>.<ext>.
# usage: tests/fuzz/run.sh [SECONDS] [TARGET...]   (after `make fuzz`)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-120}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(stl obj 3mf amf json)
for t in "${targets[@]}"; do
    bin=$root/build-fuzz/tests/fuzz/fuzz_$t
    [ -x "$bin" ] || { echo "run.sh: $bin missing: run make fuzz" >&2; exit 1; }
    corpus=$root/build-fuzz/corpus/$t
    mkdir -p "$corpus" "$root/build-fuzz/artifacts"
    dict=()
    case $t in 3mf | amf) dict=(-dict="$root/tests/fuzz/xml.dict") ;; esac
    echo "== fuzz_$t for ${seconds}s"
    "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 "${dict[@]}" \
        -artifact_prefix="$root/build-fuzz/artifacts/${t}_" "$corpus" "$root/tests/fuzz/seeds/$t" 2>&1 |
        grep -E '^(==|#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss|SUMMARY|.*ERROR|artifact)' || true
done
