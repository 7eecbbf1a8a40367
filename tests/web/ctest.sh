#!/usr/bin/env bash
# CTest's entry to the browser tests: exit 77 (skipped) when what they need is not installed,
# else run them. Usage: tests/web/ctest.sh path/to/fabsynth OUTDIR
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
for need in node "${CHROMIUM:-/usr/bin/chromium}"; do
  command -v "$need" >/dev/null 2>&1 || { echo "skipped: $need not found (FABSYNTH_WEB_DEPS=1 scripts/install-deps.sh)"; exit 77; }
done
for f in "$here/node_modules/playwright-core/package.json" "$root/web/vendor/three.module.js"; do
  [ -f "$f" ] || { echo "skipped: $f missing (scripts/web-deps.sh --tests)"; exit 77; }
done
exec node "$here/run.mjs" "$1" "$2"
