#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The two commands of the README, and a few more for developers.
#   ./run.sh demo    install what is missing, build (release), start RIMU Station on the built-in
#                    demo device (without a display: rimu monitor --demo)
#   ./run.sh test    install what is missing, build (clang, ASan+UBSan, fuzzers, -Werror), run every test,
#                    then build, install (into a temporary prefix), run and lint the Debian package
#   ./run.sh package the package step alone (packaging/ci-package.sh)
#   ./run.sh build   release build only
#   ./run.sh bench   release build, then every benchmark
set -euo pipefail
cd "$(dirname "$0")"
what="${1:-demo}"
shift || true
packaging/install-deps.sh

# ccache across clones: CI builds a fresh clone in another folder each time;
# relative paths let it reuse the cache (debug info included).
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true

jobs=$(nproc 2>/dev/null || echo 2)
case "$what" in
  demo)
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec build/release/app/station/rimu-station --demo "$@"
    fi
    # No display (SSH, a lab PC's console): the same demo device, in text.
    echo "rimu: no display; showing the demo device with 'rimu monitor' (rimu-station needs a display)" >&2
    exec build/release/app/cli/rimu monitor --demo "$@"
    ;;
  test)
    cmake --preset ci >/dev/null
    cmake --build --preset ci -j "$jobs"
    ctest --preset ci -j "$jobs" "$@"
    # then the Debian package: lean release build, cpack, unpacked into a temporary prefix, run,
    # validated and linted (packaging/ci-package.sh; RIMU_SKIP_PACKAGE=1 leaves it out)
    [ "${RIMU_SKIP_PACKAGE:-0}" = 1 ] || packaging/ci-package.sh
    ;;
  package)
    packaging/ci-package.sh
    ;;
  build)
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    ;;
  bench)
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    for b in build/release/bench/bench_*; do "$b" "$@"; done
    ;;
  *)
    echo "usage: ./run.sh demo|test|build|bench|package" >&2
    exit 2
    ;;
esac
