#!/usr/bin/env bash
# scripts/install-deps.sh and scripts/web-deps.sh on machines simulated by stubs on PATH: a fresh
# machine where dpkg-query finds nothing, one where it finds everything, no apt-get, no root and no
# sudo, a package apt does not know, an empty package list, and the npm step of the web app.
# Usage: install_deps_test.sh SOURCE_DIR [install|web]   (both parts when none is named)
set -uo pipefail
src=$(cd "${1:?usage: install_deps_test.sh SOURCE_DIR [install|web]}" && pwd)
part=${2:-all}
script=$src/scripts/install-deps.sh
bash_bin=$(command -v bash)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

check() { # name condition...
  local name=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name"
    [ -f "$tmp/out" ] && tail -n 4 "$tmp/out" | sed 's/^/    | /'
  fi
}

# A bin folder holding only the tools the scripts may use plus the stubs, so that node, npm, sudo or
# apt-get are found only where a case puts them.
make_bin() { # dir, then names of stubs to include
  local dir=$1
  shift
  rm -rf "$dir"
  mkdir -p "$dir"
  for t in bash awk grep ls cat mkdir cp dirname sed env rm touch head tail; do
    ln -s "$(command -v "$t")" "$dir/$t"
  done
  for s in "$@"; do
    cp "$tmp/stubs/$s" "$dir/$s"
    chmod +x "$dir/$s"
  done
}

mkdir -p "$tmp/stubs"
# dpkg-query -W -f=FMT P...: STUB_INSTALLED=all prints every package as installed, =none prints none
# and exits 1 (as dpkg-query does for unknown packages).
cat >"$tmp/stubs/dpkg-query" <<'EOF'
#!/usr/bin/env bash
rc=0
for a in "$@"; do
  case $a in -*) continue ;; esac
  if [ "$STUB_INSTALLED" = all ]; then echo "$a install ok installed"
  else echo "dpkg-query: no packages found matching $a" >&2; rc=1; fi
done
exit $rc
EOF
cat >"$tmp/stubs/apt-get" <<'EOF'
#!/usr/bin/env bash
echo "apt-get $*" >>"$STUB_LOG"
EOF
cat >"$tmp/stubs/apt-cache" <<'EOF'
#!/usr/bin/env bash
[ "$1" = show ] || exit 0
for u in ${STUB_UNKNOWN:-}; do [ "$2" = "$u" ] && exit 100; done
echo "Package: $2"
EOF
cat >"$tmp/stubs/id" <<'EOF'
#!/usr/bin/env bash
echo "${STUB_UID:-0}"
EOF
cat >"$tmp/stubs/sudo" <<'EOF'
#!/usr/bin/env bash
echo "sudo $*" >>"$STUB_LOG"
exec "$@"
EOF
for t in node npm; do
  printf '#!/usr/bin/env bash\necho "%s $*" >>"$STUB_LOG"\n' "$t" >"$tmp/stubs/$t"
done

lists=$tmp/lists
mkdir -p "$lists"
touch "$lists/deb.debian.org_debian_dists_bookworm_InRelease"

run() { # bin-dir, then env assignments; runs the install script, output in $tmp/out, rc in $rc
  local bin=$1
  shift
  : >"$tmp/log"
  env -i PATH="$bin" STUB_LOG="$tmp/log" FABSYNTH_APT_LISTS="$lists" "$@" "$bash_bin" "$script" >"$tmp/out" 2>&1
  rc=$?
}
install_line() { grep '^apt-get .* install ' "$tmp/log"; }
asks_for_all() { # the install call names every package of the list, each once
  local line p
  line=" $(install_line) "
  [ -n "$(install_line)" ] || return 1
  for p in "${expected[@]}"; do
    [[ $line == *" $p "* ]] || {
      echo "not asked for: $p" >>"$tmp/out"
      return 1
    }
  done
}

if [ "$part" != web ]; then
# The list the script checks: it must hold what CMakeLists.txt and the web app build with.
mapfile -t expected < <(env -i PATH=/usr/bin:/bin "$bash_bin" "$script" --list)
mapfile -t expected_web < <(env -i PATH=/usr/bin:/bin FABSYNTH_WEB_DEPS=1 "$bash_bin" "$script" --list)
has() { # word list...
  local w=$1
  shift
  for x in "$@"; do [ "$x" = "$w" ] && return 0; done
  return 1
}
for p in cmake build-essential libcgal-dev libeigen3-dev libsuitesparse-dev libbox2d-dev libgecode-dev \
  libpolyclipping-dev libcpp-httplib-dev libgtest-dev nlohmann-json3-dev lib3mf-dev; do
  check "the list holds $p" has "$p" "${expected[@]}"
done
check "the web list holds chromium" has chromium "${expected_web[@]}"

# 1. A fresh machine: nothing installed. Every package is asked for, once, and it exits 0.
make_bin "$tmp/bin" dpkg-query apt-get apt-cache id
run "$tmp/bin" STUB_INSTALLED=none
check "fresh machine: exit 0 (got $rc)" test "$rc" -eq 0
check "fresh machine: asks for every package" asks_for_all
check "fresh machine: says what it installs and why" grep -q 'missing libcgal-dev (' "$tmp/out"
check "fresh machine: no apt-get update when the lists know the packages" \
  bash -c "! grep -q 'apt-get .*update' '$tmp/log'"

# 2. Everything installed: nothing is asked, nothing printed, exit 0.
run "$tmp/bin" STUB_INSTALLED=all
check "all installed: exit 0 (got $rc)" test "$rc" -eq 0
check "all installed: apt-get never called" test ! -s "$tmp/log"
check "all installed: prints nothing" test ! -s "$tmp/out"

# 3. Empty package lists (a new container): apt-get update before the install.
rm -f "$lists"/*
run "$tmp/bin" STUB_INSTALLED=none
check "empty lists: exit 0 (got $rc)" test "$rc" -eq 0
check "empty lists: update then install" bash -c "head -1 '$tmp/log' | grep -q 'update' && tail -1 '$tmp/log' | grep -q ' install '"
touch "$lists/deb.debian.org_debian_dists_bookworm_InRelease"

# 4. A package apt does not know: one line naming it, non-zero, no install attempted.
run "$tmp/bin" STUB_INSTALLED=none STUB_UNKNOWN=libbox2d-dev
check "unknown package: non-zero" test "$rc" -ne 0
check "unknown package: names it" grep -q 'error: package not found.*libbox2d-dev' "$tmp/out"
check "unknown package: no install" bash -c "! grep -q ' install ' '$tmp/log'"

# 5. Not root: sudo is used; without sudo, a message saying how to install.
make_bin "$tmp/bin-sudo" dpkg-query apt-get apt-cache id sudo
run "$tmp/bin-sudo" STUB_INSTALLED=none STUB_UID=1000
check "not root, sudo: exit 0 (got $rc)" test "$rc" -eq 0
check "not root, sudo: installs through sudo" grep -q '^sudo apt-get .* install ' "$tmp/log"
run "$tmp/bin" STUB_INSTALLED=none STUB_UID=1000
check "not root, no sudo: non-zero" test "$rc" -ne 0
check "not root, no sudo: says so" grep -q 'error: not root and no sudo' "$tmp/out"

# 6. No apt-get at all.
make_bin "$tmp/bin-noapt" dpkg-query apt-cache id
run "$tmp/bin-noapt" STUB_INSTALLED=none
check "no apt-get: non-zero" test "$rc" -ne 0
check "no apt-get: says so" grep -q 'error: apt-get not found' "$tmp/out"

# 7. The web dependencies on a machine without node: chromium, nodejs and npm are asked for.
expected=(chromium nodejs npm)
run "$tmp/bin" STUB_INSTALLED=none FABSYNTH_WEB_DEPS=1
check "web, no node: exit 0 (got $rc)" test "$rc" -eq 0
check "web, no node: asks for chromium, nodejs, npm" asks_for_all
# With node and npm on PATH (NodeSource's nodejs bundles npm): only chromium.
make_bin "$tmp/bin-node" dpkg-query apt-get apt-cache id node npm
run "$tmp/bin-node" STUB_INSTALLED=none FABSYNTH_WEB_DEPS=1
check "web, node present: only chromium" bash -c "install_line() { grep '^apt-get .* install ' '$tmp/log'; }; install_line | grep -q ' chromium' && ! install_line | grep -q -e nodejs -e ' npm'"

fi

if [ "$part" != install ]; then
# 8. scripts/web-deps.sh: npm ci in web/ (three.js copied to web/vendor) and, with --tests, in
# tests/web/; a second run asks npm for nothing.
repo=$tmp/repo
mkdir -p "$repo/scripts" "$repo/web" "$repo/tests/web"
cp "$src/scripts/web-deps.sh" "$repo/scripts/"
cp "$src/web/package.json" "$src/web/package-lock.json" "$repo/web/"
cp "$src/tests/web/package.json" "$src/tests/web/package-lock.json" "$repo/tests/web/"
cat >"$tmp/stubs/npm" <<'EOF'
#!/usr/bin/env bash
echo "npm $* in ${PWD##*/}" >>"$STUB_LOG"
case $PWD in
  */tests/web) mkdir -p node_modules/playwright-core && echo '{}' >node_modules/playwright-core/package.json ;;
  */web) mkdir -p node_modules/three/build && echo x >node_modules/three/build/three.module.js &&
    echo x >node_modules/three/build/three.core.js && echo MIT >node_modules/three/LICENSE && echo "{}" >node_modules/three/package.json ;;
esac
EOF
make_bin "$tmp/bin-npm" npm
: >"$tmp/log"
env -i PATH="$tmp/bin-npm" STUB_LOG="$tmp/log" "$bash_bin" "$repo/scripts/web-deps.sh" --tests >"$tmp/out" 2>&1
rc=$?
check "web-deps: exit 0 (got $rc)" test "$rc" -eq 0
check "web-deps: npm ci in web" grep -q '^npm ci .* in web$' "$tmp/log"
check "web-deps: npm ci in tests/web" bash -c "grep -c '^npm ci ' '$tmp/log' | grep -qx 2"
check "web-deps: three.js in web/vendor" test -f "$repo/web/vendor/three.module.js" -a -f "$repo/web/vendor/three.LICENSE"
: >"$tmp/log"
env -i PATH="$tmp/bin-npm" STUB_LOG="$tmp/log" "$bash_bin" "$repo/scripts/web-deps.sh" --tests >"$tmp/out" 2>&1
check "web-deps: second run asks npm for nothing" test ! -s "$tmp/log"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
