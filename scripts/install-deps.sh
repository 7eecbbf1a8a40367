#!/usr/bin/env bash
# Installs the Debian packages fabsynth needs to build, test and run its demo.
# Idempotent: a fast no-op when everything is already present. FABSYNTH_WEB_DEPS=1 installs the web
# app's instead (node, npm, chromium). Exits non-zero only after one line saying what failed.
# --list prints the packages it checks. Tested by tests/setup/install_deps_test.sh.
set -euo pipefail

say() { echo "install-deps: $*"; }
fail() {
  echo "install-deps: error: $*" >&2
  exit 1
}

# package  why (shown when it is installed)
build_packages=(
  "build-essential:the C++ compiler and make"
  "cmake:the build"
  "pkg-config:finding libraries"
  "ccache:faster rebuilds"
  "clang-format:make format"
  "libpolyclipping-dev:polygon offsets and Booleans (Clipper)"
  "libeigen3-dev:linear algebra (topopt, mechanism)"
  "libsuitesparse-dev:sparse Cholesky (topopt)"
  "libbox2d-dev:2D physics (mechanism simulation)"
  "libgecode-dev:constraint solving (mechanism depth layout)"
  "libcgal-dev:exact geometry (mechanism, slicer)"
  "libgmp-dev:CGAL's exact numbers"
  "libmpfr-dev:CGAL's exact numbers"
  "libtbb-dev:threads"
  "libembree-dev:ray casting (seam visibility)"
  "nlohmann-json3-dev:JSON"
  "libcli11-dev:the command line"
  "libmuparser-dev:furniture expressions"
  "lib3mf-dev:3MF files"
  "libstb-dev:PNG pictures"
  "libcpp-httplib-dev:the web server"
  "zlib1g-dev:zip and PNG compression"
  "libgtest-dev:unit tests"
  "libgmock-dev:unit tests"
  "libbenchmark-dev:micro-benchmarks"
  "libopenblas0-serial:BLAS for CHOLMOD"
)
web_packages=("chromium:the browser tests")
# node/npm: Debian's packages unless a node with npm is already there (e.g. NodeSource's nodejs,
# which bundles npm and conflicts with Debian's npm package).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  web_packages+=("nodejs:the web app's build step and tests" "npm:three.js and playwright-core")
fi

entries=("${build_packages[@]}")
[ "${FABSYNTH_WEB_DEPS:-0}" = 1 ] && entries=("${web_packages[@]}")

packages=()
for e in "${entries[@]}"; do packages+=("${e%%:*}"); done
if [ "${1:-}" = --list ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

command -v dpkg-query >/dev/null 2>&1 || fail "dpkg-query not found: this script installs Debian packages (Debian or Ubuntu needed)"

# dpkg-query exits 1 when any package is unknown; what it printed for the others is still right.
installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null |
  awk '/ install ok installed$/ {print $1}' || true)
missing=()
for e in "${entries[@]}"; do
  p=${e%%:*}
  if ! grep -qx "$p" <<<"$installed"; then
    missing+=("$p")
    say "missing $p (${e#*:})"
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

command -v apt-get >/dev/null 2>&1 || fail "apt-get not found; install by hand: ${missing[*]}"
SUDO=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || fail "not root and no sudo; as root run: apt-get install ${missing[*]}"
  SUDO=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
apt_get() { "${SUDO[@]}" apt-get -o DPkg::Lock::Timeout=600 "$@"; }

lists=$(ls -A "${FABSYNTH_APT_LISTS:-/var/lib/apt/lists}" 2>/dev/null | grep -v -e '^lock$' -e '^partial$' || true)
if [ -z "$lists" ] || ! apt-cache show "${missing[0]}" >/dev/null 2>&1; then
  say "apt-get update (package lists missing or stale)"
  apt_get update -q || fail "apt-get update failed"
fi
unknown=()
for p in "${missing[@]}"; do
  apt-cache show "$p" >/dev/null 2>&1 || unknown+=("$p")
done
[ ${#unknown[@]} -eq 0 ] || fail "package not found in the apt sources: ${unknown[*]}"

say "installing ${#missing[@]} packages: ${missing[*]}"
apt_get install -y -q --no-install-recommends "${missing[@]}" || fail "apt-get install failed for: ${missing[*]}"
say "installed ${missing[*]}"
