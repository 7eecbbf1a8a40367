#!/usr/bin/env bash
# Installs the Debian packages fabsynth needs to build, test and run its demo.
# Idempotent: a fast no-op when everything is already present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache clang-format
  libpolyclipping-dev libeigen3-dev libsuitesparse-dev libbox2d-dev libgecode-dev
  libcgal-dev libgmp-dev libmpfr-dev libtbb-dev libembree-dev
  nlohmann-json3-dev libcli11-dev libmuparser-dev lib3mf-dev libstb-dev
  libcpp-httplib-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
  libopenblas0-serial
)
if [ "${FABSYNTH_WEB_DEPS:-0}" = 1 ]; then
  packages+=(chromium)
  # node/npm: Debian's packages unless a node with npm is already there (e.g. NodeSource's nodejs,
  # which bundles npm and conflicts with Debian's npm package).
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
fi

installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null | awk '/install ok installed/ {print $1}')
missing=()
for p in "${packages[@]}"; do
  grep -qx "$p" <<<"$installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
if [ -z "$(ls -A /var/lib/apt/lists 2>/dev/null | grep -v -e lock -e partial)" ] || ! apt-cache show "${missing[0]}" >/dev/null 2>&1; then
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -q
fi
$SUDO apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends "${missing[@]}"
