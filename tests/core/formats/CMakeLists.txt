# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_st_datalog SOURCES TestStDatalogDecoder.cpp LABELS unit)
rimu_test(test_csv_decoder SOURCES TestCsvDecoder.cpp LABELS unit)
rimu_test(test_frame_table SOURCES TestFrameTable.cpp)
rimu_test(test_channel_collector SOURCES TestChannelCollector.cpp LABELS unit)
rimu_test(test_table_decoder SOURCES TestTableDecoder.cpp)
rimu_test(test_compact_samples SOURCES TestCompactSamples.cpp LABELS unit)
