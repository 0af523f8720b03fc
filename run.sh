#!/usr/bin/env bash
# surfindent set-up and entry point, for Debian 12 (YADE 2023.02a) and Debian 13 (YADE 2025.2.0).
#
#   ./run.sh demo     install what is missing, build the plugin, run the impact demo
#   ./run.sh test     install what is missing, build the plugin, run the whole test suite
#   ./run.sh build    install what is missing and build the plugin only
#   ./run.sh deps     install the Debian packages only
#
# Runs as root, or as a user with sudo (used for apt-get and for installing the plugin
# into YADE's system libDir). Every step is idempotent: a second run only rebuilds what
# changed. Without root or sudo, the plugin is still built and usable through
# YADE_PREFIX=build/prefix (see README).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BUILD=$ROOT/build
PREFIX=$BUILD/prefix
PY=/usr/bin/python3
export DEBIAN_FRONTEND=noninteractive

say() { printf '\n== %s\n' "$*"; }
die() { printf 'run.sh: error: %s\n' "$*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo -E "$@"
  else return 1; fi
}

can_be_root() { [ "$(id -u)" = 0 ] || { command -v sudo >/dev/null && sudo -n true 2>/dev/null; }; }

missing() {  # the given packages that are not installed
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

apt_install() {
  local need
  need=$(missing "$@")
  [ -z "$need" ] && return 0
  say "installing Debian packages: $(echo $need)"
  if ! as_root true 2>/dev/null; then
    die "packages missing ($(echo $need)); run as root or with sudo"
  fi
  if [ ! -f "$BUILD/.apt-updated" ] || [ -n "$(find "$BUILD/.apt-updated" -mmin +360 2>/dev/null)" ]; then
    as_root apt-get update -q || die "apt-get update failed"
    mkdir -p "$BUILD" && touch "$BUILD/.apt-updated"
  fi
  # shellcheck disable=SC2086
  as_root apt-get install -y -q --no-install-recommends $need || die "apt-get install failed"
}

yade_libdir() {
  echo "/usr/lib/$($PY -c 'import sysconfig; print(sysconfig.get_config_var("MULTIARCH"))')/yade-double"
}

deps() {
  [ -f /etc/debian_version ] || die "this set-up is for Debian 12 or 13"
  # YADE first: the build dependencies follow its features.
  apt_install yade python3 python3-numpy python3-scipy python3-matplotlib python3-h5py python3-pytest python3-pytest-xdist python3-flake8 \
    python3-mypy python3-distributed python3-vtk9
  local libdir features pyver pkgs
  libdir=$(yade_libdir)
  features=$($PY "$ROOT/tools/yade_defines.py" "$libdir" --features)
  pyver=$($PY -c 'import sys; print("%d%d" % sys.version_info[:2])')
  pkgs="g++ cmake make bzip2 binutils dpkg-dev ca-certificates python3-dev libeigen3-dev
        libboost-python-dev libboost-serialization-dev libboost-log-dev libboost-thread-dev
        libboost-system-dev libboost-iostreams-dev libboost-filesystem-dev libboost-date-time-dev
        libboost-regex-dev libboost-chrono-dev libboost-program-options-dev libboost-atomic-dev"
  case " $features " in *" MPI "*) pkgs="$pkgs libopenmpi-dev";; esac
  case " $features " in *" CGAL "*) pkgs="$pkgs libcgal-dev libgmp-dev";; esac
  case " $features " in *" MPFR "*) pkgs="$pkgs libmpfr-dev libmpfrc++-dev libmpc-dev libgmp-dev";; esac
  # shellcheck disable=SC2086
  apt_install $pkgs
  [ -n "$pyver" ] || die "cannot read the Python version"
}

make_prefix() {  # YADE_PREFIX folder: links to every system plugin, plus ours from the build
  local libdir rel dest f
  libdir=$(yade_libdir)
  rel=${libdir#/usr/}
  dest=$PREFIX/$rel
  rm -rf "$PREFIX"
  mkdir -p "$dest"
  for f in "$libdir"/*; do
    case "$(basename "$f")" in libSurfaceIndentation.so) continue;; esac
    ln -s "$f" "$dest/"
  done
  ln -s "$BUILD/cmake/libSurfaceIndentation.so" "$dest/libSurfaceIndentation.so"
}

smoke_test() {  # the plugin loads into YADE and the engine can be created
  local out
  out=$(YADE_PREFIX=$PREFIX yade -n -x "$ROOT/tools/smoke.py" 2>&1) || { echo "$out" | tail -20; die "the plugin does not load into YADE"; }
  echo "$out" | grep "^surfindent:" || true
}

announce_install() {  # say what installing the plugin into YADE's libDir does to the one there
  local libdir=$1 installed built
  installed=$libdir/libSurfaceIndentation.so
  built=$BUILD/cmake/libSurfaceIndentation.so
  if [ ! -e "$installed" ]; then
    echo "installing the plugin into $libdir (plain 'yade' loads it from there)"
  elif ! cmp -s "$installed" "$built"; then
    echo "replacing the installed plugin $installed (of $(date -r "$installed" '+%Y-%m-%d %H:%M')) with this build;" \
      "every 'yade' on this machine loads the new one"
  fi
}

build() {
  deps
  local libdir tree
  libdir=$(yade_libdir)
  say "YADE $(dpkg-query -W -f='${Version}' yade) on Debian $(cat /etc/debian_version): getting and adapting YADE's headers"
  tree=$($PY "$ROOT/tools/yade_source.py" --out "$BUILD/yade-src" --libdir "$libdir") || die "cannot get YADE's source headers"
  say "building the plugin against $tree"
  cmake -S "$ROOT" -B "$BUILD/cmake" -DYADE_SOURCE_TREE="$tree" -DYADE_LIBDIR="$libdir" >"$BUILD/cmake-configure.log" 2>&1 \
    || { tail -30 "$BUILD/cmake-configure.log"; die "cmake configure failed (log: $BUILD/cmake-configure.log)"; }
  cmake --build "$BUILD/cmake" -j"$(nproc)" 2>&1 | grep -vE "pragma message|BOOST_PRAGMA|BOOST_HEADER_DEPRECATED|^\s+[0-9]+ \||^\s+\||In file included|^\s+from " \
    || true
  [ "${PIPESTATUS[0]}" = 0 ] && [ -f "$BUILD/cmake/libSurfaceIndentation.so" ] || die "the plugin build failed"
  make_prefix
  smoke_test
  if can_be_root; then
    announce_install "$libdir"
    as_root cmake --install "$BUILD/cmake" >/dev/null || die "installing the plugin into $libdir failed"
    YADE_PREFIX= yade -n -x "$ROOT/tools/smoke.py" >/dev/null 2>&1 || die "the installed plugin does not load"
    echo "installed: $libdir/libSurfaceIndentation.so (plain 'yade' loads it)"
  else
    echo "not root: plugin not installed system-wide; use YADE_PREFIX=$PREFIX yade ..."
  fi
}

demo() {
  build
  run_demo
}

run_demo() {  # the demo's run, with the plugin in $PREFIX (tests/test_readme_examples.py runs it without the build)
  say "demo: steel sphere R = 10 mm at 20 m/s on the grid rs = 0.25 mm, ov = 2, H = 1.7 GPa"
  mkdir -p "$ROOT/out"
  # the demo's own files are replaced on every run (--force); no YADE launcher, so no banner and no servers
  YADE_PREFIX=$PREFIX "$ROOT/scripts/impact.py" --out "$ROOT/out/impact.h5" --plot "$ROOT/out/impact.png" --force \
    || die "the demo failed"
}

tests() {  # two workers, a test file each (pytest-xdist; the slow tests are single-threaded runs): -n 1 for one
  build
  say "tests: $PY -m pytest -n 2 --dist loadfile (Debian's Python, plugin from $PREFIX)"
  cd "$ROOT"
  SURFINDENT_YADE_PREFIX=$PREFIX $PY -m pytest -n 2 --dist loadfile "$@"
}

[ "${BASH_SOURCE[0]}" = "$0" ] || return 0    # sourced (tests/test_run_sh.py): the functions only

case "${1:-}" in
  demo) demo ;;
  test) shift; tests "$@" ;;
  build) build ;;
  deps) deps ;;
  *) sed -n '2,13p' "$0"; exit 2 ;;
esac
