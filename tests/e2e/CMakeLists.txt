# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_e2e_cli SOURCES TestCliDecode.cpp LABELS "e2e")
add_dependencies(test_e2e_cli rimu)
rimu_test(test_e2e_pty SOURCES TestPtyDevice.cpp LIBS Qt6::SerialPort LABELS "e2e")
add_dependencies(test_e2e_pty rimu)
