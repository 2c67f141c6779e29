# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_port_list SOURCES TestPortList.cpp LIBS rimu_link LABELS unit)
