#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The two commands of the README, and a few more for developers.
#   ./run.sh demo    install what is missing, build (release), start RIMU Station on the built-in
#                    demo device (without a display: rimu monitor --demo)
#   ./run.sh test    install what is missing, build the release tree (gcc, as demo does, tests
#                    included) and the CI tree (clang, ASan+UBSan, fuzzers, -Werror), run every
#                    test in the CI tree and the unit and Python tests in the release tree, then
#                    package the release tree, install it (into a temporary prefix), run and lint it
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
# Two trees (release and the sanitizer CI tree with debug info) outgrow ccache's 5 GB default.
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-25G}"

jobs=$(nproc 2>/dev/null || echo 2)
t_start=$(date +%s)
stamp() {  # stamp STEP: one line per step with the minutes and seconds since the start
  local s=$(($(date +%s) - t_start))
  printf 'run.sh: [%2d:%02d] %s\n' $((s / 60)) $((s % 60)) "$1" >&2
}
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
    # 1. The release tree exactly as './run.sh demo' builds it (gcc, tests and benchmarks
    #    included): a break there fails CI too.
    stamp "release build (gcc)"
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    # 2. The CI tree: clang 14, ASan + UBSan, libFuzzer targets, -Werror; every test runs here.
    stamp "ci build (clang, sanitizers)"
    cmake --preset ci >/dev/null
    cmake --build --preset ci -j "$jobs"
    stamp "ci tests"
    ctest --preset ci -j "$jobs" "$@"
    # 3. The release tree's unit tests: gcc at -O2 without sanitizers is what users run; and the
    #    Python module's tests (label python; the sanitizer tree does not build the module).
    stamp "release unit and python tests"
    ctest --preset release -L 'unit|python' -j "$jobs"
    # 4. The Debian package from that release tree: cpack, unpacked into a temporary prefix, run,
    #    validated and linted (packaging/ci-package.sh; RIMU_SKIP_PACKAGE=1 leaves it out).
    stamp "package"
    [ "${RIMU_SKIP_PACKAGE:-0}" = 1 ] || RIMU_PACKAGE_BUILD_DIR=build/release packaging/ci-package.sh
    stamp "done"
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
