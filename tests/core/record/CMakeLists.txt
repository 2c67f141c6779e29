# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_manifest SOURCES TestManifest.cpp LABELS unit)
rimu_test(test_characterization SOURCES TestCharacterization.cpp LABELS unit)
rimu_test(test_recorder SOURCES TestRecorder.cpp LABELS unit)
rimu_test(test_split_decode SOURCES TestSplitDecode.cpp LABELS unit)
