#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# CI step after the sanitizer test build (./run.sh test calls it; ./run.sh package runs it alone):
#   1. rimu and rimu-station from a release tree: RIMU_PACKAGE_BUILD_DIR (./run.sh test passes
#      build/release, which it has just built) or else a lean one in build/package (no tests, no
#      benchmarks; ccache makes a re-run cheap);
#   2. cpack -G DEB (dependencies computed by dpkg-shlibdeps);
#   3. the package unpacked with `dpkg -x` into a fresh temporary prefix — not `dpkg -i`: CI and the
#      developers' machines must not change the system's /usr; the runtime libraries are there
#      already because they are build dependencies. Set RIMU_CI_DPKG_INSTALL=1 on a throwaway
#      machine (as root) to install it for real with `apt-get install ./rimu_*.deb` as well;
#   4. `rimu --version` and `rimu-station --version` (offscreen) run from that prefix, plus a
#      one-second simulate/decode round trip with the packaged rimu; `import rimu` from the
#      package's dist-packages and its example, when the tree builds the Python module;
#   5. desktop-file-validate, appstreamcli validate --no-net and lintian (errors fail) over the
#      unpacked files and the .deb, each when installed (packaging/install-deps.sh installs them).
# Prints one line per step with its wall time in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${RIMU_PACKAGE_BUILD_DIR:-build/package}"
jobs=$(nproc 2>/dev/null || echo 2)
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR=true

t0=$(date +%s%N)
step() {  # step NAME: the wall time since the last step
  local now ms
  now=$(date +%s%N)
  ms=$(((now - t0) / 1000000))
  printf 'package: %-28s %4d.%01d s\n' "$1" $((ms / 1000)) $((ms % 1000 / 100))
  t0=$now
}
die() {
  echo "package: $*" >&2
  exit 1
}

# A release tree that exists already (./run.sh test builds build/release, tests included) is
# used as it is: no second release build. Otherwise a lean one: no tests, no benchmarks.
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRIMU_BUILD_TESTS=OFF \
    -DRIMU_BUILD_BENCH=OFF >/dev/null
fi
grep -q '^CMAKE_BUILD_TYPE:STRING=Release$' "$build/CMakeCache.txt" ||
  die "$build is not a Release tree: the package is built from release binaries"
targets=(rimu rimu-station rimu_packaging_files)
# the Python module, when the tree builds it (RIMU_PYTHON)
python_module=0
if grep -q '^RIMU_PYTHON:BOOL=ON$' "$build/CMakeCache.txt"; then
  targets+=(rimu_python)
  python_module=1
fi
cmake --build "$build" --target "${targets[@]}" -j "$jobs"
step "release build"

rm -f "$build"/rimu_*.deb
(cd "$build" && cpack -G DEB >/dev/null) || die "cpack -G DEB failed (see $build/_CPack_Packages)"
debs=("$build"/rimu_*.deb)
[ -f "${debs[0]}" ] || die "cpack wrote no $build/rimu_*.deb"
deb="${debs[0]}"
depends=$(dpkg-deb -f "$deb" Depends)
case "$depends" in
  *libqt6widgets6*) ;;
  *) die "$deb: Depends does not name libqt6widgets6 (shlibdeps did not run?): '$depends'" ;;
esac
step "cpack -G DEB"

prefix=$(mktemp -d "${TMPDIR:-/tmp}/rimu-pkg.XXXXXX")
trap 'rm -rf "$prefix"' EXIT
dpkg -x "$deb" "$prefix"
for f in usr/bin/rimu usr/bin/rimu-station usr/share/applications/org.rimu.Station.desktop \
  usr/share/metainfo/org.rimu.Station.metainfo.xml \
  usr/share/icons/hicolor/scalable/apps/org.rimu.Station.svg \
  usr/share/icons/hicolor/48x48/apps/org.rimu.Station.png usr/lib/udev/rules.d/60-rimu.rules \
  usr/share/man/man1/rimu.1.gz usr/share/man/man1/rimu-station.1.gz \
  usr/share/doc/rimu/copyright usr/share/doc/rimu/user-guide.md \
  usr/share/doc/rimu/troubleshooting.md usr/share/doc/rimu/images/station-live.png \
  usr/share/doc/rimu/examples/firmware_example.c usr/share/doc/rimu/examples/rimu_protocol.h; do
  [ -e "$prefix/$f" ] || die "$deb does not contain /$f"
done
# translations: each translations/*.ts is in the package, as a .qm file under
# /usr/share/rimu/translations or embedded in rimu-station (Qt resource names are UTF-16)
for ts in translations/*.ts; do
  [ -e "$ts" ] || continue
  qm=$(basename "$ts" .ts).qm
  if [ ! -e "$prefix/usr/share/rimu/translations/$qm" ] &&
    ! { strings -e b "$prefix/usr/bin/rimu-station"; strings -e l "$prefix/usr/bin/rimu-station"; } |
    grep -x "$qm" >/dev/null; then
    die "$deb has no $qm for $ts (neither in /usr/share/rimu/translations nor embedded)"
  fi
done
version=$(sed -n 's/^project(rimu VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
out=$(QT_QPA_PLATFORM=offscreen "$prefix/usr/bin/rimu" --version)
[ "$out" = "rimu $version" ] || die "installed rimu --version printed '$out', expected 'rimu $version'"
out=$(QT_QPA_PLATFORM=offscreen "$prefix/usr/bin/rimu-station" --version)
[ "$out" = "rimu-station $version" ] ||
  die "installed rimu-station --version printed '$out', expected 'rimu-station $version'"
"$prefix/usr/bin/rimu" simulate --duration 1 --out "$prefix/one.rimu" >/dev/null
stats=$("$prefix/usr/bin/rimu" decode "$prefix/one.rimu" --stats | tail -n 1)
case "$stats" in
  "frames=125 crc_errors=0 "*) ;;
  *) die "installed rimu: decoding a 1 s simulation gave '$stats', expected frames=125 crc_errors=0" ;;
esac
# the firmware example as a firmware engineer finds it in the package (docs/firmware.md)
if command -v cc >/dev/null; then
  ex="$prefix/usr/share/doc/rimu/examples"
  "$prefix/usr/bin/rimu" weights tests/data/fusion/allan-cube.json --method equal \
    --out "$prefix/w.json" >/dev/null
  "$prefix/usr/bin/rimu" export "$prefix/w.json" --format c-header --out "$prefix/rimu_weights.h" >/dev/null
  "$prefix/usr/bin/rimu" export "$prefix/w.json" --format blob --out "$prefix/w.bin" >/dev/null
  cc -std=c99 -Wall -Wextra -Werror -pedantic-errors -I "$ex" -I "$prefix" \
    "$ex/firmware_example.c" -o "$prefix/firmware_example"
  "$prefix/firmware_example" "$prefix/w.bin" | grep '^weights: blob accepted, 6 boards' >/dev/null ||
    die "the packaged firmware example does not accept the packaged rimu's blob"
fi
# the Python module from the package's dist-packages (Debian's python3, docs/python.md), and
# the packaged example with it
if [ "$python_module" = 1 ]; then
  site="$prefix/usr/lib/python3/dist-packages"
  compgen -G "$site/rimu.cpython-*.so" >/dev/null || die "$deb does not contain the Python module"
  [ -e "$site/rimu.pyi" ] || die "$deb does not contain /usr/lib/python3/dist-packages/rimu.pyi"
  got=$(cd "$prefix" && PYTHONPATH="$site" /usr/bin/python3 -c \
    'import rimu; r = rimu.read("one.rimu"); print(rimu.__version__, r["stats"]["frames"])')
  [ "$got" = "$version 125" ] || die "import rimu from the package printed '$got', expected '$version 125'"
  "$prefix/usr/bin/rimu" simulate --duration 60 --out "$prefix/sixty.rimu" >/dev/null
  PYTHONPATH="$site" /usr/bin/python3 "$prefix/usr/share/doc/rimu/examples/allan_weights.py" \
    "$prefix/sixty.rimu" --png "$prefix/allan.png" >/dev/null ||
    die "the packaged example docs/examples/allan_weights.py failed"
fi
echo "package: $deb installed into $prefix: $out; Depends: $depends"
step "dpkg -x, run from prefix"

if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$prefix/usr/share/applications/org.rimu.Station.desktop"
else
  echo "package: desktop-file-validate not installed: skipped" >&2
fi
if command -v appstreamcli >/dev/null; then
  appstreamcli validate --no-net "$prefix/usr/share/metainfo/org.rimu.Station.metainfo.xml"
else
  echo "package: appstreamcli not installed: skipped" >&2
fi
step "desktop + appstream validate"
if command -v lintian >/dev/null; then
  # --fail-on error: warnings are shown, only errors fail (the issue's "lintian without errors")
  lintian --fail-on error --allow-root "$deb"
else
  echo "package: lintian not installed: skipped" >&2
fi
step "lintian"

if [ "${RIMU_CI_DPKG_INSTALL:-0}" = 1 ]; then
  [ "$(id -u)" -eq 0 ] || die "RIMU_CI_DPKG_INSTALL=1 needs root"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q "$PWD/$deb" >/dev/null
  [ "$(rimu --version)" = "rimu $version" ] || die "apt-installed rimu --version is wrong"
  [ "$(QT_QPA_PLATFORM=offscreen rimu-station --version)" = "rimu-station $version" ] ||
    die "apt-installed rimu-station --version is wrong"
  step "apt-get install ./deb"
fi
echo "package: OK $deb"
