/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * rimu_calibration_load.h — include once, after the rimu_calibration.h that
 * `rimu calibrate ... --header rimu_calibration.h` wrote (docs/calibration.md),
 * in the one file of a port that sets the device up:
 *
 *   #include "rimu_calibration.h"
 *   #include "rimu_calibration_load.h"
 *   ...
 *   rimu_dev_init(&dev, &cfg);
 *   rimu_load_calibration(&dev);
 *
 * The header's boards are taken in order (its first entry for the device's
 * board 0, ...; `rimu calibrate` writes them in the recording's board order);
 * a device board beyond the header's keeps the identity. Returns the number
 * of boards calibrated. The header's latency and thermal coefficients are not
 * applied (rimu_dev_cal_from_header). */
#ifndef RIMU_CALIBRATION_LOAD_H
#define RIMU_CALIBRATION_LOAD_H

#include "rimu_device.h"

static unsigned rimu_load_calibration(rimu_dev *dev) {
  unsigned b = 0;
  for (; b < (unsigned)RIMU_CALIBRATION_BOARDS && b < dev->cfg.n_boards; ++b) {
    const rimu_board_calibration *k = &rimu_calibration[b];
    rimu_board_cal c;
    rimu_dev_cal_from_header(&c, dev->cfg.boards[b].face, k->acc_bias_mg, k->acc_scale_ppm,
                             k->acc_nonorth_mrad, k->gyr_bias_dps, k->gyr_scale_ppm,
                             k->alignment_mrad);
    rimu_dev_set_calibration(dev, b, &c);
  }
  return b;
}

#endif /* RIMU_CALIBRATION_LOAD_H */
