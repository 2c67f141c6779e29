// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/MagCalibration.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

namespace rimu::attitude {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kBands = kSphereBands, kSectors = kSphereSectors;

int cellOf(const Eigen::Vector3d& d) {
  const int band = std::clamp(int((d.z() + 1) * 0.5 * kBands), 0, kBands - 1);
  double az = std::atan2(d.y(), d.x());
  if (az < 0) az += 2 * kPi;
  const int sec = std::clamp(int(az / (2 * kPi) * kSectors), 0, kSectors - 1);
  return band * kSectors + sec;
}

Eigen::Vector3d cellCentre(int cell) {
  const int band = cell / kSectors, sec = cell % kSectors;
  const double z = -1 + (band + 0.5) * 2.0 / kBands;
  const double az = (sec + 0.5) * 2 * kPi / kSectors;
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(az), r * std::sin(az), z};
}

}  // namespace

int sphereCell(const Eigen::Vector3d& dir) { return cellOf(dir); }

void sphereCoverage(const std::vector<Eigen::Vector3d>& dirs, double* coverage_pct,
                    double* max_gap_deg) {
  std::vector<char> hit(kBands * kSectors, 0);
  std::vector<Eigen::Vector3d> sub;
  const size_t step = std::max<size_t>(1, dirs.size() / 4000);
  for (size_t i = 0; i < dirs.size(); ++i) {
    hit[size_t(cellOf(dirs[i]))] = 1;
    if (i % step == 0) sub.push_back(dirs[i]);
  }
  size_t n = 0;
  for (char h : hit) n += h ? 1 : 0;
  if (coverage_pct) *coverage_pct = 100.0 * double(n) / double(hit.size());
  if (max_gap_deg) {
    double worst = sub.empty() ? 180 : 0;
    for (int c = 0; c < kBands * kSectors && !sub.empty(); ++c) {
      const Eigen::Vector3d cc = cellCentre(c);
      double best = -1;
      for (const auto& d : sub) best = std::max(best, cc.dot(d));
      worst = std::max(worst, std::acos(std::clamp(best, -1.0, 1.0)) * 180 / kPi);
    }
    *max_gap_deg = worst;
  }
}

Result<MagCalibration> fitMagCalibration(const std::vector<Eigen::Vector3d>& raw,
                                         const MagCalThresholds& th) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(raw.size());
  for (const auto& p : raw)
    if (p.allFinite()) pts.push_back(p);
  if (pts.size() < std::max<size_t>(th.min_samples, 10))
    return Error{"magnetometer calibration: " + std::to_string(pts.size()) +
                 " usable samples, expected at least " +
                 std::to_string(std::max<size_t>(th.min_samples, 10)) +
                 " (rotate the sensor through many orientations)"};
  // Normalise for conditioning: x' = (x - mu) / s.
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mu += p;
  mu /= double(pts.size());
  double s = 0;
  for (const auto& p : pts) s += (p - mu).squaredNorm();
  s = std::sqrt(s / double(pts.size()));
  if (!(s > 1e-12)) return Error{"magnetometer calibration: all samples are equal"};
  Eigen::Matrix<double, 10, 10> S = Eigen::Matrix<double, 10, 10>::Zero();
  for (const auto& p0 : pts) {
    const Eigen::Vector3d p = (p0 - mu) / s;
    Eigen::Matrix<double, 10, 1> d;
    d << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), 2 * p.y() * p.z(), 2 * p.x() * p.z(),
        2 * p.x() * p.y(), 2 * p.x(), 2 * p.y(), 2 * p.z(), 1;
    S.selfadjointView<Eigen::Lower>().rankUpdate(d);
  }
  S = S.selfadjointView<Eigen::Lower>();
  // Li & Griffiths eq. 11-14 with k = 4.
  const double k = 4;
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  C.topLeftCorner<3, 3>().setConstant(k / 2 - 1);
  C.topLeftCorner<3, 3>().diagonal().setConstant(-1);
  C.bottomRightCorner<3, 3>().diagonal().setConstant(-k);
  const Eigen::Matrix<double, 6, 6> S11 = S.topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 4> S12 = S.topRightCorner<6, 4>();
  const Eigen::Matrix4d S22 = S.bottomRightCorner<4, 4>();
  Eigen::FullPivLU<Eigen::Matrix4d> lu22(S22);
  if (!lu22.isInvertible())
    return Error{"magnetometer calibration: the samples do not span 3-D space (degenerate fit)"};
  const Eigen::Matrix<double, 4, 6> T = -lu22.solve(S12.transpose());
  const Eigen::Matrix<double, 6, 6> Mred = C.inverse() * (S11 + S12 * T);
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(Mred);
  if (es.info() != Eigen::Success)
    return Error{"magnetometer calibration: eigen decomposition failed"};
  int best = -1;
  double bestVal = 0;
  for (int i = 0; i < 6; ++i) {
    const auto ev = es.eigenvalues()[i];
    if (std::abs(ev.imag()) < 1e-9 * (1 + std::abs(ev.real())) && ev.real() > bestVal) {
      bestVal = ev.real();
      best = i;
    }
  }
  if (best < 0) return Error{"magnetometer calibration: no ellipsoid fits the samples"};
  Eigen::Matrix<double, 6, 1> v1 = es.eigenvectors().col(best).real();
  const Eigen::Vector4d v2 = T * v1;
  Eigen::Matrix3d M;
  M << v1[0], v1[5], v1[4], v1[5], v1[1], v1[3], v1[4], v1[3], v1[2];
  const Eigen::Vector3d u(v2[0], v2[1], v2[2]);
  const double d = v2[3];
  Eigen::FullPivLU<Eigen::Matrix3d> luM(M);
  if (!luM.isInvertible()) return Error{"magnetometer calibration: degenerate ellipsoid"};
  const Eigen::Vector3d c = -luM.solve(u);
  const double kk = c.dot(M * c) - d;
  Eigen::Matrix3d Mn = M / kk;  // (x - c)^T Mn (x - c) = 1 in normalised units
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> se(0.5 * (Mn + Mn.transpose()));
  if (se.info() != Eigen::Success || !(se.eigenvalues().minCoeff() > 0))
    return Error{"magnetometer calibration: the fitted quadric is not an ellipsoid"};
  // Back to raw units: Mraw = Mn / s^2, centre mu + s c.
  const Eigen::Vector3d ev = se.eigenvalues() / (s * s);
  const double F = std::pow(ev.prod(), -1.0 / 6.0);
  MagCalibration cal;
  cal.hard_iron_uT = mu + s * c;
  cal.soft_iron =
      F * se.eigenvectors() * ev.cwiseSqrt().asDiagonal() * se.eigenvectors().transpose();
  cal.field_uT = F;
  cal.samples = pts.size();
  double e2 = 0;
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector3d m = cal.apply(p);
    e2 += (m.norm() - F) * (m.norm() - F);
    dirs.push_back(m.normalized());
  }
  cal.fit_error_pct = 100 * std::sqrt(e2 / double(pts.size())) / F;
  cal.direction_noise_deg = std::atan(cal.fit_error_pct / 100) * 180 / kPi;
  cal.directions_resolved = cal.direction_noise_deg <= th.max_direction_noise_deg;
  if (cal.directions_resolved) {
    sphereCoverage(dirs, &cal.coverage_pct, &cal.max_gap_deg);
  } else {
    cal.coverage_pct = 0;  // no direction was resolved, so none was visited
    cal.max_gap_deg = 180;
  }
  std::string why;
  char buf[200];
  auto add = [&](const std::string& what) { why += (why.empty() ? "" : "; ") + what; };
  if (!cal.directions_resolved) {
    std::snprintf(buf, sizeof buf,
                  "directions not resolved: the samples scatter %.1f %% of the fitted field "
                  "(%.1f deg > %.1f deg), a field that did not turn: rotate the sensor",
                  cal.fit_error_pct, cal.direction_noise_deg, th.max_direction_noise_deg);
    add(buf);
  }
  if (cal.fit_error_pct > th.max_fit_error_pct) {
    std::snprintf(buf, sizeof buf, "fit error %.2f %% > %.2f %%", cal.fit_error_pct,
                  th.max_fit_error_pct);
    add(buf);
  }
  if (cal.coverage_pct < th.min_coverage_pct) {
    std::snprintf(buf, sizeof buf, "coverage %.1f %% < %.1f %%", cal.coverage_pct,
                  th.min_coverage_pct);
    add(buf);
  }
  if (cal.max_gap_deg > th.max_gap_deg) {
    std::snprintf(buf, sizeof buf, "largest gap %.1f deg > %.1f deg", cal.max_gap_deg,
                  th.max_gap_deg);
    add(buf);
  }
  if (F < th.min_field_uT || F > th.max_field_uT) {
    std::snprintf(buf, sizeof buf, "field %.1f uT outside %.0f..%.0f uT", F, th.min_field_uT,
                  th.max_field_uT);
    add(buf);
  }
  cal.pass = why.empty();
  cal.verdict = cal.pass ? "pass" : why;
  return cal;
}

std::string MagCalibration::toJson() const {
  nlohmann::ordered_json j;
  j["hard_iron_uT"] = {hard_iron_uT.x(), hard_iron_uT.y(), hard_iron_uT.z()};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({soft_iron(i, 0), soft_iron(i, 1), soft_iron(i, 2)});
  j["soft_iron"] = rows;
  j["field_uT"] = field_uT;
  j["fit_error_pct"] = fit_error_pct;
  j["coverage_pct"] = coverage_pct;
  j["max_gap_deg"] = max_gap_deg;
  j["direction_noise_deg"] = direction_noise_deg;
  j["samples"] = samples;
  j["pass"] = pass;
  j["verdict"] = verdict;
  return j.dump(2) + "\n";
}

Result<MagCalibration> MagCalibration::fromJson(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return Error{"not a JSON object (expected the output of rimu magcal)"};
  MagCalibration c;
  auto num = [](const nlohmann::json& v, double& out) {
    if (!v.is_number()) return false;
    out = v.get<double>();
    return std::isfinite(out);
  };
  const auto h = j.find("hard_iron_uT");
  if (h == j.end() || !h->is_array() || h->size() != 3)
    return Error{"\"hard_iron_uT\": expected an array of 3 numbers [uT]"};
  for (int i = 0; i < 3; ++i)
    if (!num((*h)[size_t(i)], c.hard_iron_uT[i]))
      return Error{"\"hard_iron_uT\"[" + std::to_string(i) + "]: expected a finite number"};
  const auto s = j.find("soft_iron");
  if (s == j.end() || !s->is_array() || s->size() != 3)
    return Error{"\"soft_iron\": expected 3 rows of 3 numbers"};
  for (int i = 0; i < 3; ++i) {
    const auto& row = (*s)[size_t(i)];
    if (!row.is_array() || row.size() != 3)
      return Error{"\"soft_iron\"[" + std::to_string(i) + "]: expected a row of 3 numbers"};
    for (int k = 0; k < 3; ++k)
      if (!num(row[size_t(k)], c.soft_iron(i, k)))
        return Error{"\"soft_iron\"[" + std::to_string(i) + "][" + std::to_string(k) +
                     "]: expected a finite number"};
  }
  if (std::abs(c.soft_iron.determinant()) < 1e-9)
    return Error{"\"soft_iron\": the matrix is singular"};
  c.field_uT = c.fit_error_pct = c.coverage_pct = c.max_gap_deg = std::nan("");
  if (auto f = j.find("field_uT"); f != j.end()) num(*f, c.field_uT);
  if (auto f = j.find("fit_error_pct"); f != j.end()) num(*f, c.fit_error_pct);
  if (auto f = j.find("coverage_pct"); f != j.end()) num(*f, c.coverage_pct);
  if (auto f = j.find("max_gap_deg"); f != j.end()) num(*f, c.max_gap_deg);
  c.direction_noise_deg = std::nan("");
  if (auto f = j.find("direction_noise_deg"); f != j.end()) num(*f, c.direction_noise_deg);
  if (auto f = j.find("pass"); f != j.end() && f->is_boolean()) c.pass = f->get<bool>();
  c.verdict = c.pass ? "pass" : "unknown";
  return c;
}

}  // namespace rimu::attitude
