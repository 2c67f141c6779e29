# SPDX-License-Identifier: GPL-3.0-or-later
# The package's files from the source tree (the .deb itself is built, unpacked and linted by
# packaging/ci-package.sh, the last step of ./run.sh test).
rimu_test(test_packaging_files SOURCES TestPackagingFiles.cpp LABELS "unit")
add_dependencies(test_packaging_files rimu)
