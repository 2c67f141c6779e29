// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Synthetic Allan results for catalog tests and benchmarks: n boards x
// (gyr, acc) x (x, y, z); N = base * (1 + 0.02 b) in display units (the
// accelerometer a tenth of it), board `odd` (0-based) times `factor`; B = N/2
// in SI; K not determined; `points` curve points at tau = 0.008 * 2^i s.
#include <cmath>
#include <string>

#include "record/AllanJson.h"
#include "record/AllanJsonReader.h"

namespace rimu::test {

inline record::AllanResult syntheticAllan(int n, double base, int points = 5, int odd = -1,
                                           double factor = 1) {
  record::AllanResult r;
  r.input = "synthetic";
  for (int b = 1; b <= n; ++b)
    for (const char* sensor : {"gyr", "acc"})
      for (const char* axis : {"x", "y", "z"}) {
        record::ChannelResult c;
        c.source = "b" + std::to_string(b);
        c.sensor = sensor;
        c.axis = axis;
        c.name = c.source + "." + sensor + "." + axis;
        c.has_params = record::sensorKindOf(sensor, &c.kind);
        c.unit = c.kind == allan::SensorKind::Gyro ? "rad/s" : "m/s^2";
        c.rate_hz = 125;
        double nDisp = (c.kind == allan::SensorKind::Gyro ? base : base / 10) * (1 + 0.02 * b);
        if (b - 1 == odd) nDisp *= factor;
        const double N = allan::fromDisplay(c.kind, allan::Term::N, nDisp);
        c.params[1] = {true, N, 0.97 * N, 1.03 * N, "", false, false, ""};
        c.params[2] = {true, 0.5 * N, 0.45 * N, 0.55 * N, "", false, false, ""};
        c.params[3].reason = "its +1/2 slope region is not reached";
        c.readout[1] = {true, N, 1.0};
        for (int i = 0; i < points; ++i) {
          const double tau = 0.008 * std::pow(2.0, i);
          c.points.push_back(
              {tau, N / std::sqrt(tau), 0.9 * N / std::sqrt(tau), 1.1 * N / std::sqrt(tau)});
        }
        r.channels.push_back(c);
      }
  return r;
}

}  // namespace rimu::test
