#!/usr/bin/env bash
# Screenshots of every tab of the web app under "$out"/web/ (the browser tests take them).
# Needs node, chromium and the npm packages (make web; FABSYNTH_WEB_DEPS=1): skipped without them.
set -euo pipefail
bin=$1; out=$2
if ! command -v node >/dev/null || [ ! -x "${CHROMIUM:-/usr/bin/chromium}" ]; then
  echo "web demo skipped: needs node and chromium (FABSYNTH_WEB_DEPS=1 scripts/install-deps.sh)"
  exit 0
fi
bash scripts/web-deps.sh --tests
mkdir -p "$out/web"
node tests/web/run.mjs "$bin" "$out/web" > "$out/web/browser-tests.txt" 2>&1 || {
  tail -20 "$out/web/browser-tests.txt"; echo "web demo: some browser checks failed (see $out/web/browser-tests.txt)"; }
