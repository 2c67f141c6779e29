// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/Earth.h"

#include <cmath>
#include <numbers>

namespace rimu::model {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// WGS-84 defining and derived constants, NIMA TR8350.2 (3rd ed., 2000),
// tables 3.1, 3.3 and eq. 4-1 / 4-3.
constexpr double kSemiMajor_m = 6378137.0;           // a
constexpr double kFlattening = 1.0 / 298.257223563;  // f
constexpr double kEccentricity2 = 6.69437999014e-3;  // e^2
constexpr double kGammaEquator_mps2 = 9.7803253359;  // gamma_e
constexpr double kSomiglianaK = 0.00193185265241;    // k = b gamma_p / (a gamma_e) - 1
constexpr double kGravityRatioM = 0.00344978650684;  // m = omega^2 a^2 b / GM

}  // namespace

double EarthModel::gravity_mps2() const {
  // Somigliana: gamma(phi) = gamma_e (1 + k sin^2 phi) / sqrt(1 - e^2 sin^2 phi)
  const double s = std::sin(latitude_deg * kDeg);
  const double s2 = s * s;
  const double g0 =
      kGammaEquator_mps2 * (1.0 + kSomiglianaK * s2) / std::sqrt(1.0 - kEccentricity2 * s2);
  // Height: gamma(phi, h) = gamma(phi) [1 - (2/a)(1 + f + m - 2 f sin^2 phi) h + 3 h^2 / a^2]
  const double h = height_m;
  return g0 *
         (1.0 -
          2.0 / kSemiMajor_m * (1.0 + kFlattening + kGravityRatioM - 2.0 * kFlattening * s2) * h +
          3.0 * h * h / (kSemiMajor_m * kSemiMajor_m));
}

Eigen::Vector3d EarthModel::gravity_n() const { return {0.0, 0.0, gravity_mps2()}; }

Eigen::Vector3d EarthModel::earthRate_n() const {
  const double lat = latitude_deg * kDeg;
  return {kEarthRate_radps * std::cos(lat), 0.0, -kEarthRate_radps * std::sin(lat)};
}

Eigen::Vector3d EarthModel::magneticField_n_uT() const {
  // F (cos I cos D, cos I sin D, sin I): inclination positive down,
  // declination positive east of true north.
  const double inc = inclination_deg * kDeg;
  const double dec = declination_deg * kDeg;
  return {field_uT * std::cos(inc) * std::cos(dec), field_uT * std::cos(inc) * std::sin(dec),
          field_uT * std::sin(inc)};
}

}  // namespace rimu::model
