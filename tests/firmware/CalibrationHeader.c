/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * The calibration header `rimu calibrate --header` writes, compiled as a
 * firmware port compiles it (C99, the firmware's warnings as errors), and
 * loaded into a device by firmware/core/rimu_calibration_load.h. The header is
 * tests/data/firmware/rimu_calibration.h; test_firmware_core checks that it is
 * what toCHeader writes for calibration.json beside it. */
#include "rimu_calibration.h"
#include "rimu_calibration_load.h"

unsigned rimu_test_load_calibration(rimu_dev *dev);
unsigned rimu_test_load_calibration(rimu_dev *dev) { return rimu_load_calibration(dev); }
