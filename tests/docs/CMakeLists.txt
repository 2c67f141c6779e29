# SPDX-License-Identifier: GPL-3.0-or-later
# The documentation's promises: every `rimu` command's --help (options, units, an example) and
# the firmware guide's example (docs/examples/firmware_example.c) compiled and run.
rimu_test(test_docs_cli_help SOURCES TestCliHelp.cpp LABELS "e2e")
add_dependencies(test_docs_cli_help rimu)
rimu_test(test_docs_firmware_example SOURCES TestFirmwareExample.cpp LABELS "e2e")
add_dependencies(test_docs_firmware_example rimu)
