#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the Debian 12 packages RIMU needs to build, test and run — only
# those that are missing, so a ready machine pays nothing. Everything comes
# from Debian; nothing is downloaded at build time.
set -euo pipefail

packages=(
  # toolchain: gcc for release builds, clang 14 for the sanitizer + libFuzzer CI build
  build-essential cmake ninja-build ccache pkg-config clang-14 libclang-rt-14-dev
  # Qt 6 (Widgets, Charts, SerialPort, SQL/SQLite, Test, Linguist tools, SVG)
  qt6-base-dev qt6-base-dev-tools qt6-charts-dev qt6-serialport-dev qt6-tools-dev
  qt6-tools-dev-tools qt6-l10n-tools libqt6sql6-sqlite qt6-svg-dev libqt6opengl6-dev libgl-dev
  # engines
  libeigen3-dev nlohmann-json3-dev
  # tests: zlib reads the gzipped GPS reference record (tests/data/allan-reference/gps)
  zlib1g-dev
  # sessions (issue 7): Qt Network for the UDP/TCP source (in qt6-base-dev), the HDF5 export
  # (C API) with h5dump for its test, poppler-utils (pdfinfo, pdftoppm) for the PDF report test
  libhdf5-dev hdf5-tools poppler-utils
  # benchmarks, headless GUI runs and screenshots
  libbenchmark-dev xvfb xauth
  # the NumPy reference of the Allan benchmark (bench/allantools_numpy.py)
  python3-numpy
  # the lab catalog (issue 22): Qt's PostgreSQL driver; PostgreSQL 15 for the throwaway test
  # cluster (tests/support/pg-cluster); GNU parallel for the batch-characterization test
  libqt6sql6-psql postgresql parallel
  # and a throwaway single-node Slurm for the job-array test (tests/support/slurm-cluster)
  slurm-wlm munge
  # the Python module rimu (python/, docs/python.md): pybind11 and the Python headers to build
  # it, pytest for its tests (ctest -L python); matplotlib (optional) for the example's plot
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-matplotlib
  # the package step of ./run.sh test (packaging/ci-package.sh) and test_packaging_files:
  # dpkg-shlibdeps, the validators of the desktop entry and the AppStream metainfo, lintian,
  # groff for the man pages
  dpkg-dev desktop-file-utils appstream lintian groff-base
  # the firmware (issue 24, firmware/): the Cortex-M4F cross compiler and its C library for the
  # QEMU and NUCLEO-F446RE images, QEMU's netduinoplus2 machine for the emulated-device test
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "rimu: installing missing Debian packages: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "rimu: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
