# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_port_list SOURCES TestPortList.cpp LIBS rimu_link LABELS unit)
rimu_test(test_network_source SOURCES TestNetworkSource.cpp LIBS rimu_link Qt6::Network LABELS unit)
