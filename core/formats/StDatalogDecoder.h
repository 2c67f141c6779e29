// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Decoder for the CSV files ST's SensorTile firmware writes to its microSD
// card (the research note hardware.md section 2.5):
//
// - STSW-STLKT01 V2.0.0 "DataLog" (SDCARD_Datalog build), file
//   SensorTile_Log_N%03d.csv. Header, exactly:
//     T [ms],AccX [mg],AccY [mg],AccZ [mg],GyroX [mdps],GyroY [mdps],
//     GyroZ [mdps],MagX [mgauss],MagY [mgauss],MagZ [mgauss],P [mB],T [°C],H [%]
//   rows "%d, %d, %d, %d, %d, %d, %d, %d, %d, %d, %5.2f, %5.2f, %4.1f\r\n".
//   The degree sign is accepted as UTF-8, Latin-1, U+FFFD or '?' (files get
//   re-encoded on the way).
// - FP-SNS-ALLMEMS1 V3.4.0 "MEMS" log (MemsData_*.csv): header
//     hh:mm:ss ,AccX [mg],...,MagZ [mgauss],P [mB],T1 [C],T2 [C],H [%],
//     qi,qj,qk,qs,Batt%
//   Time is the RTC's hh:mm:ss (1 s resolution), unwrapped across midnight;
//   t_s counts from midnight of the first row's day. Temperature is T1.
//
// Each row gives one SensorFrame with one board ("b1") in the board's own
// sensor axes: acc mg -> m/s^2, gyro mdps -> rad/s, mag mgauss -> uT,
// temperature from the cradle's HTS221 column (NaN when both it and the
// humidity are exactly 0: the firmware writes 0.00 and 0.0 when the cradle
// sensor is absent). Status: gyr, acc and mag fresh on every row, temp fresh
// when the temperature is not NaN. seq = data row index (from 0, counting bad
// rows too, so a skipped row shows as a hole in seq). Pressure, humidity,
// quaternion and battery are not part of SensorFrame and are dropped.
//
// Firmware gotcha (STSW-STLKT01 getSensorsData()): the Acc columns come from
// the LSM303AGR accelerometer, not the LSM6DSM; gyro is the LSM6DSM, mag the
// LSM303AGR. So acc and gyro of these files are from two different chips.
//
// A wrong or missing header is fatal (error(), nothing emitted). A bad row
// (field count, non-number, a line over 64 KiB) is counted in
// stats().malformed (a bad unterminated last line in stats().truncated) with
// the first one in first_problem, and skipped; more than 1 % of the rows bad
// is an error (csv::kMaxBadRowFraction, judged by finish()). Time going
// backwards is an error naming the line (csv::timeBackwards); a step over
// 1.5x the median of the first steps counts in stats().gaps (final after
// finish()).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "formats/CsvDecoder.h"
#include "protocol/Frames.h"

namespace rimu {

class StDatalogDecoder : public Decoder {
 public:
  enum class Variant { Unknown, DataLog, AllMems };

  // The DataLog header as STSW-STLKT01 V2.0.0 writes it (UTF-8 degree sign).
  static constexpr std::string_view kDataLogHeader =
      "T [ms],AccX [mg],AccY [mg],AccZ [mg],GyroX [mdps],GyroY [mdps],GyroZ [mdps],MagX "
      "[mgauss],MagY [mgauss],MagZ [mgauss],P [mB],T [\u00B0C],H [%]";
  // The FP-SNS-ALLMEMS1 V3.4.0 SD log header.
  static constexpr std::string_view kAllMemsHeader =
      "hh:mm:ss ,AccX [mg],AccY [mg],AccZ [mg],GyroX [mdps],GyroY [mdps],GyroZ [mdps],MagX "
      "[mgauss],MagY [mgauss],MagZ [mgauss],P [mB],T1 [C],T2 [C],H [%],qi,qj,qk,qs,Batt%";

  void feed(const uint8_t* data, size_t n, FrameSink& sink) override;
  void finish(FrameSink& sink) override;

  // Which firmware wrote the file (Unknown until the header is read).
  Variant variant() const { return variant_; }

 private:
  void onLine(std::string_view line, uint64_t number, bool overlong, bool terminated,
              FrameSink& sink);
  void header(std::string_view line, uint64_t number);
  void row(std::string_view line, uint64_t number, bool terminated, FrameSink& sink);

  Variant variant_ = Variant::Unknown;
  bool failed_ = false;
  uint64_t row_index_ = 0;
  uint64_t prev_line_ = 0;  // line of the previous time stamp
  // AllMems: midnight unwrapping.
  bool has_tod_ = false;
  double prev_tod_s_ = 0;
  uint64_t days_ = 0;
  std::vector<std::string_view> fields_;
  csv::LineSplitter lines_;
  csv::GapCounter gaps_;
};

}  // namespace rimu
