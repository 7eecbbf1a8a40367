#!/usr/bin/env bash
# Build-time npm step of the web app (never at run time): three.js for the page, copied into
# web/vendor/ which the server serves; playwright-core for the browser tests in tests/web/.
# Needs node and npm (FABSYNTH_WEB_DEPS=1 scripts/install-deps.sh). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
npm_install() {  # dir
  if [ -f "$1/package-lock.json" ]; then
    (cd "$1" && npm ci --no-audit --no-fund --loglevel=error)
  else
    (cd "$1" && npm install --no-audit --no-fund --loglevel=error)
  fi
}
[ -f web/node_modules/three/package.json ] || npm_install web
mkdir -p web/vendor
for f in three.module.js three.core.js; do
  src=web/node_modules/three/build/$f
  [ -f "$src" ] && cp -p "$src" web/vendor/
done
cp -p web/node_modules/three/LICENSE web/vendor/three.LICENSE
if [ "${1:-}" = --tests ]; then
  [ -f tests/web/node_modules/playwright-core/package.json ] || npm_install tests/web
fi
