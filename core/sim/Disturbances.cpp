// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/Disturbances.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "model/Earth.h"

namespace rimu::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTapRing_hz = 100;                // the mount's ring after a knock
constexpr double kTapDecay_s = 0.010;              // its decay time constant
constexpr double kTapLength_s = 10 * kTapDecay_s;  // e^-10: over
constexpr double kMagnetRamp_s = 2.0;

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e && std::isfinite(v);
}

Error bad(const std::string& spec, const std::string& why) {
  return Error{"--disturb \"" + spec + "\": " + why +
               " (expected KIND@T_S[+DURATION_S][:VALUE[,VALUE2]], KIND tap, vibration, "
               "magnet, attached-magnet or field-drift)"};
}

const Eigen::Vector3d kDiagonal = Eigen::Vector3d(1, 1, 1).normalized();

// The acceleration of a ring-down v(t) = e^(-t/T) sin(w t) (peak velocity
// scale 1) at t >= 0: dv/dt; zero before the knock and after it has decayed.
double ringAcceleration(double t) {
  if (t < 0 || t > kTapLength_s) return 0;
  const double w = 2 * kPi * kTapRing_hz;
  return std::exp(-t / kTapDecay_s) * (w * std::cos(w * t) - std::sin(w * t) / kTapDecay_s);
}

// The largest |dv/dt| of that ring (at t = 0: w), for the peak in g.
constexpr double kRingPeak = 2 * kPi * kTapRing_hz;

// 0 outside [t0, t0 + d], 1 inside, linear ramps of r at both ends.
double window(double t, double t0, double d, double r) {
  if (t < t0 || t > t0 + d) return 0;
  const double rr = std::min(r, d / 2);
  if (rr <= 0) return 1;
  return std::min({1.0, (t - t0) / rr, (t0 + d - t) / rr});
}

}  // namespace

Result<DisturbanceSpec> parseDisturbance(const std::string& spec) {
  DisturbanceSpec d;
  d.text = spec;
  const auto at = spec.find('@');
  if (at == std::string::npos) return bad(spec, "no @T_S");
  const std::string kind = spec.substr(0, at);
  if (kind == "tap")
    d.kind = DisturbanceKind::Tap;
  else if (kind == "vibration")
    d.kind = DisturbanceKind::Vibration;
  else if (kind == "magnet")
    d.kind = DisturbanceKind::Magnet;
  else if (kind == "attached-magnet")
    d.kind = DisturbanceKind::AttachedMagnet;
  else if (kind == "field-drift")
    d.kind = DisturbanceKind::FieldDrift;
  else
    return bad(spec, "unknown kind \"" + kind + "\"");
  std::string rest = spec.substr(at + 1), values;
  if (const auto c = rest.find(':'); c != std::string::npos) {
    values = rest.substr(c + 1);
    rest = rest.substr(0, c);
  }
  std::string tText = rest, dText;
  if (const auto p = rest.find('+'); p != std::string::npos) {
    tText = rest.substr(0, p);
    dText = rest.substr(p + 1);
  }
  if (!number(tText, d.t_s) || d.t_s < 0 || d.t_s > 1e9)
    return bad(spec, "T_S \"" + tText + "\" is not a time in 0 .. 1e9 s");
  if (!dText.empty() && (!number(dText, d.duration_s) || !(d.duration_s > 0) || d.duration_s > 1e9))
    return bad(spec, "DURATION_S \"" + dText + "\" is not a time in (0, 1e9] s");
  if (d.kind != DisturbanceKind::Tap && dText.empty())
    return bad(spec, kind + " needs +DURATION_S");
  std::string v1 = values, v2;
  if (const auto c = values.find(','); c != std::string::npos) {
    v1 = values.substr(0, c);
    v2 = values.substr(c + 1);
  }
  if (!number(v1, d.value)) return bad(spec, "VALUE \"" + v1 + "\" is not a number");
  const bool takesTwo = d.kind == DisturbanceKind::Tap || d.kind == DisturbanceKind::Vibration;
  if (!v2.empty() && !takesTwo) return bad(spec, kind + " takes one VALUE");
  if (d.kind == DisturbanceKind::Tap) {
    d.value2 = 2;
    if (!v2.empty() && (!number(v2, d.value2) || !(d.value2 > 0) || d.value2 > 50))
      return bad(spec, "taps per second \"" + v2 + "\": expected 0 < rate <= 50");
    if (!(d.value > 0) || d.value > 1000) return bad(spec, "peak: expected 0 < g <= 1000");
  } else if (d.kind == DisturbanceKind::Vibration) {
    d.value2 = 50;
    if (!v2.empty() && (!number(v2, d.value2) || !(d.value2 > 0) || d.value2 > 1e5))
      return bad(spec, "frequency \"" + v2 + "\": expected 0 < Hz <= 100000");
    if (!(d.value > 0) || d.value > 100) return bad(spec, "amplitude: expected 0 < g <= 100");
  } else if (d.kind == DisturbanceKind::FieldDrift) {
    if (std::abs(d.value) > 180) return bad(spec, "turn: expected -180 .. 180 deg");
  } else if (std::abs(d.value) > 5000) {
    return bad(spec, "field: expected -5000 .. 5000 uT");
  }
  return d;
}

Result<std::vector<DisturbanceSpec>> parseDisturbances(const std::vector<std::string>& specs) {
  std::vector<DisturbanceSpec> out;
  for (const auto& s : specs) {
    auto d = parseDisturbance(s);
    if (!d) return d.error();
    out.push_back(*d);
  }
  return out;
}

Eigen::Vector3d Disturbances::driftedField(double t_s, const Eigen::Vector3d& m_n) const {
  double turn_deg = 0;
  for (const auto& d : specs_) {
    if (d.kind != DisturbanceKind::FieldDrift || t_s < d.t_s) continue;
    turn_deg += d.value * std::min(1.0, (t_s - d.t_s) / d.duration_s);
  }
  if (turn_deg == 0) return m_n;
  return Eigen::AngleAxisd(turn_deg * kPi / 180, Eigen::Vector3d::UnitZ()) * m_n;
}

void Disturbances::apply(double t_s, const Eigen::Matrix3d& C_bn, Eigen::Vector3d& f_b,
                         Eigen::Vector3d& m_b_uT) const {
  for (const auto& d : specs_) {
    switch (d.kind) {
      case DisturbanceKind::Tap: {
        // Taps at t0, t0 + 1/rate, ... (one when no duration).
        const double period = 1 / d.value2;
        const double last = d.duration_s > 0 ? std::floor(d.duration_s / period + 1e-9) : 0;
        double a = 0;
        // The knocks still ringing at t_s (at most kTapLength_s / period + 1).
        for (double k = std::max(0.0, std::floor((t_s - d.t_s - kTapLength_s) / period)); k <= last;
             ++k) {
          const double tk = d.t_s + k * period;
          if (tk > t_s) break;
          a += ringAcceleration(t_s - tk);
        }
        f_b += (d.value * model::kStandardGravity_mps2 / kRingPeak * a) * kDiagonal;
        break;
      }
      case DisturbanceKind::Vibration:
        if (t_s >= d.t_s && t_s <= d.t_s + d.duration_s)
          f_b += (d.value * model::kStandardGravity_mps2 *
                  std::sin(2 * kPi * d.value2 * (t_s - d.t_s))) *
                 kDiagonal;
        break;
      case DisturbanceKind::Magnet:
        // Magnetic east in NED is +y.
        m_b_uT +=
            C_bn * Eigen::Vector3d(0, d.value * window(t_s, d.t_s, d.duration_s, kMagnetRamp_s), 0);
        break;
      case DisturbanceKind::AttachedMagnet:
        if (t_s >= d.t_s && t_s <= d.t_s + d.duration_s) m_b_uT.x() += d.value;
        break;
      case DisturbanceKind::FieldDrift:
        break;  // driftedField()
    }
  }
}

}  // namespace rimu::sim
