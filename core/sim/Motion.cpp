// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/Motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "model/Earth.h"
#include "model/Turntable.h"

namespace rimu::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Quintic smoothstep s(x) = 10x^3 - 15x^4 + 6x^5 on [0, 1]: s(0) = 0, s(1) = 1,
// s' and s'' vanish at both ends, so a rate ramp shaped by it keeps the
// angular acceleration continuous.
double smooth(double x) { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
double smoothD1(double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }
double smoothD2(double x) { return 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x); }
// Its integral from 0 to x; 1/2 at x = 1.
double smoothInt(double x) { return x * x * x * x * (2.5 + x * (-3.0 + x)); }

// Plain scalar vector and quaternion types for the per-frame evaluation:
// at() runs once per simulated frame and ~10^6 times in the tests, which use
// unoptimised sanitizer builds where Eigen expression templates are slow.
struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 unit(int axis) { return {axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0, axis == 2 ? 1.0 : 0.0}; }
Eigen::Vector3d toEigen(V3 v) { return {v.x, v.y, v.z}; }
V3 fromEigen(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};
Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
Quat normalized(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}
// exp(u angle / 2) for a unit axis u.
Quat axisAngle(V3 u, double angle_rad) {
  const double s = std::sin(0.5 * angle_rad);
  return {std::cos(0.5 * angle_rad), s * u.x, s * u.y, s * u.z};
}
// q v q*: v' = v + 2 r x (r x v + w v), r = vector part.
V3 rotate(const Quat& q, V3 v) {
  const V3 r{q.x, q.y, q.z};
  const V3 t = cross(r, v) + q.w * v;
  return v + 2.0 * cross(r, t);
}
Eigen::Quaterniond toEigen(const Quat& q) { return {q.w, q.x, q.y, q.z}; }

// A value that ramps from 0 to `peak` over ramp_s (smoothstep), holds for
// plateau_s, and ramps back to 0 over ramp_s. eval() gives its integral since
// the start, the value and its derivative.
struct Trapezoid {
  double ramp_s = 0;
  double plateau_s = 0;
  double peak = 0;

  double duration_s() const { return 2.0 * ramp_s + plateau_s; }
  double total() const { return peak * (ramp_s + plateau_s); }

  struct Eval {
    double integral = 0, value = 0, deriv = 0;
  };
  Eval eval(double tau) const {
    Eval e;
    tau = std::clamp(tau, 0.0, duration_s());
    if (ramp_s <= 0.0) {  // a rest (or an instant plateau): constant value
      e.value = peak;
      e.integral = peak * tau;
      return e;
    }
    if (tau < ramp_s) {
      const double x = tau / ramp_s;
      e.value = peak * smooth(x);
      e.integral = peak * ramp_s * smoothInt(x);
      e.deriv = peak * smoothD1(x) / ramp_s;
    } else if (tau < ramp_s + plateau_s) {
      e.value = peak;
      e.integral = peak * (0.5 * ramp_s + (tau - ramp_s));
    } else {
      const double y = std::min(1.0, (tau - ramp_s - plateau_s) / ramp_s);
      e.value = peak * (1.0 - smooth(y));
      e.integral = peak * (0.5 * ramp_s + plateau_s + ramp_s * (y - smoothInt(y)));
      e.deriv = -peak * smoothD1(y) / ramp_s;
    }
    return e;
  }
};

// One factor of a chain of rotations about fixed axes: exp(u * angle).
struct Factor {
  V3 u{0, 0, 1};
  double angle = 0, rate = 0, acc = 0;
};

// Body rate and its derivative of q = q0 * exp(u1 a1) * ... * exp(un an)
// (q0 constant). With C_i = Q_{i+1} ... Q_n and v_i = C_i^T u_i:
//   w  = sum_i v_i a_i'
//   w' = sum_i v_i a_i'' + a_i' (v_i x W_{>i}),  W_{>i} = sum_{j>i} v_j a_j'
// because d/dt C^T = -[w_C x] C^T and w_C = W_{>i}.
template <size_t N>
void chainRates(const std::array<Factor, N>& f, size_t n, V3& w, V3& dw) {
  Quat m;  // C_i^T
  w = {};
  dw = {};
  for (size_t k = n; k-- > 0;) {
    const V3 v = rotate(m, f[k].u);
    dw = dw + f[k].acc * v + f[k].rate * cross(v, w);
    w = w + f[k].rate * v;
    if (k > 0) m = m * conj(axisAngle(f[k].u, f[k].angle));
  }
}

// A script of segments, each a rotation about an axis fixed in the body with
// a trapezoidal rate (a rest has zero rate), starting level (identity).
class AttitudeScript {
 public:
  void add(const Eigen::Vector3d& axis, const Trapezoid& tr) {
    Segment s;
    s.t0 = end_s_;
    s.tr = tr;
    s.axis = fromEigen(Eigen::Vector3d(axis.normalized()));
    s.q0 = qEnd_;
    segs_.push_back(s);
    qEnd_ = normalized(qEnd_ * axisAngle(s.axis, tr.total()));
    end_s_ += tr.duration_s();
  }
  void rest(double d_s) { add(Eigen::Vector3d::UnitZ(), Trapezoid{0.0, d_s, 0.0}); }
  // Turn by angle_deg about axis with a peak rate of peak_dps and smooth
  // ramps of ramp_s (shortened if the angle is too small for a plateau).
  void move(const Eigen::Vector3d& axis, double angle_deg, double peak_dps, double ramp_s) {
    const double peak = std::copysign(peak_dps * kDeg, angle_deg);
    double plateau = std::abs(angle_deg / peak_dps) - ramp_s;
    if (plateau < 0) {
      ramp_s = std::abs(angle_deg / peak_dps);
      plateau = 0;
    }
    add(axis, Trapezoid{ramp_s, plateau, peak});
  }

  double end_s() const { return end_s_; }
  Eigen::Quaterniond qEnd() const { return toEigen(qEnd_); }

  // The constant part and the moving factor at time t.
  void eval(double t, Quat& q0, Factor& f) const {
    f = Factor{};
    if (segs_.empty() || t >= end_s_) {
      q0 = qEnd_;
      return;
    }
    auto it = std::upper_bound(segs_.begin(), segs_.end(), t,
                               [](double x, const Segment& s) { return x < s.t0; });
    const Segment& s = (it == segs_.begin()) ? segs_.front() : *std::prev(it);
    const Trapezoid::Eval e = s.tr.eval(t - s.t0);
    q0 = s.q0;
    f.u = s.axis;
    f.angle = e.integral;
    f.rate = e.value;
    f.acc = e.deriv;
  }

 private:
  struct Segment {
    double t0 = 0;
    Trapezoid tr;
    V3 axis{0, 0, 1};
    Quat q0;
  };
  std::vector<Segment> segs_;
  double end_s_ = 0;
  Quat qEnd_;
};

// Small attitude wobble: body-side Rz(yaw) Ry(pitch) Rx(roll), each angle a
// sum of sinusoids times a smooth on/off envelope (C2 at its ends).
struct Wobble {
  struct Sine {
    double amp_deg, freq_hz, phase_rad;
  };
  double on_s = 0, off_s = 0, ramp_s = 2.0;
  std::array<std::array<Sine, 3>, 3> sines{};  // [roll, pitch, yaw][term]

  bool active(double t) const { return t > on_s && t < off_s; }

  // Angles, rates, accelerations of (roll, pitch, yaw) at t.
  void eval(double t, std::array<double, 3>& a, std::array<double, 3>& da,
            std::array<double, 3>& dda) const {
    double e = 1, de = 0, dde = 0;
    if (t < on_s + ramp_s) {
      const double x = std::clamp((t - on_s) / ramp_s, 0.0, 1.0);
      e = smooth(x);
      de = smoothD1(x) / ramp_s;
      dde = smoothD2(x) / (ramp_s * ramp_s);
    } else if (t > off_s - ramp_s) {
      const double x = std::clamp((off_s - t) / ramp_s, 0.0, 1.0);
      e = smooth(x);
      de = -smoothD1(x) / ramp_s;
      dde = smoothD2(x) / (ramp_s * ramp_s);
    }
    const double tau = t - on_s;
    for (size_t k = 0; k < 3; ++k) {
      double s = 0, ds = 0, dds = 0;
      for (const Sine& sn : sines[k]) {
        const double w = 2.0 * kPi * sn.freq_hz;
        const double amp = sn.amp_deg * kDeg;
        const double ph = w * tau + sn.phase_rad;
        s += amp * std::sin(ph);
        ds += amp * w * std::cos(ph);
        dds -= amp * w * w * std::sin(ph);
      }
      a[k] = e * s;
      da[k] = de * s + e * ds;
      dda[k] = dde * s + 2.0 * de * ds + e * dds;
    }
  }
};

// A scripted vertical acceleration pulse (NED z, m/s^2).
struct VerticalPulse {
  double t0 = 0;
  Trapezoid tr;
};

class ScriptedProfile final : public MotionProfile {
 public:
  ScriptedProfile(std::string name, double heading_deg, AttitudeScript script)
      : name_(std::move(name)),
        qHead_(axisAngle(unit(2), heading_deg * kDeg)),
        script_(std::move(script)) {}

  void setFlight(std::vector<VerticalPulse> pulses, const Wobble& wobble) {
    flight_ = true;
    pulses_ = std::move(pulses);
    wobble_ = wobble;
  }

  std::string name() const override { return name_; }
  double naturalDuration_s() const override { return script_.end_s(); }

  Kinematics at(double t_s) const override {
    const double t = (t_s > 0.0) ? t_s : 0.0;  // also maps NaN to 0
    std::array<Factor, 4> f;
    size_t n = 1;
    Quat q0;
    script_.eval(t, q0, f[0]);
    const Quat qScript = q0 * axisAngle(f[0].u, f[0].angle);
    Quat q = qScript;
    if (flight_ && wobble_.active(t)) {
      std::array<double, 3> a{}, da{}, dda{};  // roll, pitch, yaw
      wobble_.eval(t, a, da, dda);
      f[1] = Factor{unit(2), a[2], da[2], dda[2]};
      f[2] = Factor{unit(1), a[1], da[1], dda[1]};
      f[3] = Factor{unit(0), a[0], da[0], dda[0]};
      n = 4;
      q = q * axisAngle(f[1].u, f[1].angle) * axisAngle(f[2].u, f[2].angle) *
          axisAngle(f[3].u, f[3].angle);
    }
    V3 w, dw;
    chainRates(f, n, w, dw);
    Kinematics k;
    k.q_nb = toEigen(normalized(qHead_ * q));
    k.w_b_radps = toEigen(w);
    k.dw_b_radps2 = toEigen(dw);
    if (flight_) k.a_n_mps2 = toEigen(rotate(qHead_, droneAcceleration(t, qScript)));
    return k;
  }

 private:
  // Thrust along body -z of the scripted attitude, sized so that the vertical
  // acceleration is the scripted one: a = g e_z - T c, c = R e_z (body z in
  // NED), T = (g - a_v) / c_z. Level: a = (0, 0, a_v); pitched nose down by
  // theta: a forward = g tan(theta).
  V3 droneAcceleration(double t, const Quat& qScript) const {
    double av = 0;
    for (const VerticalPulse& p : pulses_) {
      if (t > p.t0 && t < p.t0 + p.tr.duration_s()) av += p.tr.eval(t - p.t0).value;
    }
    const V3 c = rotate(qScript, unit(2));
    const double thrust = (model::kStandardGravity_mps2 - av) / std::max(c.z, 0.1);
    return {-thrust * c.x, -thrust * c.y, av};
  }

  std::string name_;
  Quat qHead_;
  AttitudeScript script_;
  bool flight_ = false;
  std::vector<VerticalPulse> pulses_;
  Wobble wobble_;
};

AttitudeScript turntableScript() {
  AttitudeScript s;
  s.rest(model::kTurntableLead_s);
  for (const model::TurntablePlateau& p : model::turntablePlateaus()) {
    s.add(Eigen::Vector3d::Unit(p.axis),
          Trapezoid{model::kTurntableRamp_s, model::kTurntablePlateau_s, p.rate_dps * kDeg});
    s.rest(model::kTurntableRest_s);
  }
  return s;
}

AttitudeScript tumbleScript() {
  constexpr double kMinMove_s = 3.0;
  constexpr double kMaxRate_dps = 80.0;
  std::vector<Eigen::Quaterniond> poses;
  for (const Eigen::Vector3d& p : tumblePoses_hpr_deg()) {
    poses.push_back(quaternionFromHpr_deg(p.x(), p.y(), p.z()));
  }
  poses.push_back(poses.front());  // end level, where it started
  AttitudeScript s;
  s.rest(kTumbleRest_s);  // the first pose is level (identity)
  for (size_t i = 1; i < poses.size(); ++i) {
    const Eigen::AngleAxisd rel(s.qEnd().conjugate() * poses[i]);  // angle in [0, pi]
    const double angle = rel.angle();
    const double dur = std::max(kMinMove_s, 2.0 * angle / (kMaxRate_dps * kDeg));
    s.add(rel.axis(), Trapezoid{0.5 * dur, 0.0, angle / (0.5 * dur)});
    s.rest(kTumbleRest_s);
  }
  return s;
}

// Tilt about `axis` by sign * tilt_deg, hold, back to level (the drone now
// flies at some speed), coast, the mirrored tilt to stop, hold, level, rest.
// The horizontal acceleration of the second half is exactly the negative of
// the first, so the speed ends at zero.
void tiltTrip(AttitudeScript& s, const Eigen::Vector3d& axis, double tilt_deg, double peak_dps,
              double ramp_s, double hold_s, double coast_s) {
  s.move(axis, tilt_deg, peak_dps, ramp_s);
  s.rest(hold_s);
  s.move(axis, -tilt_deg, peak_dps, ramp_s);
  s.rest(coast_s);
  s.move(axis, -tilt_deg, peak_dps, ramp_s);
  s.rest(hold_s);
  s.move(axis, tilt_deg, peak_dps, ramp_s);
  s.rest(1.0);
}

std::unique_ptr<MotionProfile> flightProfile(double heading_deg) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  // Take-off and landing: 2 m/s^2 for 1.25 s (2.5 m/s), 1 s coast, the same
  // pulse reversed to stop; 7.5 m of height change.
  const Trapezoid up{0.75, 0.5, -2.0};
  const Trapezoid down{0.75, 0.5, 2.0};
  constexpr double kPulseGap_s = 3.0;  // pulse start to pulse start
  constexpr double kVertical_s = 5.0;  // the whole take-off or landing

  AttitudeScript s;
  std::vector<VerticalPulse> pulses;
  s.rest(10.0);  // on the ground
  const double takeoff = s.end_s();
  pulses.push_back({takeoff, up});
  pulses.push_back({takeoff + kPulseGap_s, down});
  s.rest(kVertical_s + 2.0);  // climb, then hover

  // Slow manual rotations (~10 deg/s).
  s.move(z, 90.0, 10.0, 1.0);
  s.rest(2.0);
  s.move(z, -90.0, 10.0, 1.0);
  s.rest(2.0);
  for (const Eigen::Vector3d& axis : {y, x}) {
    tiltTrip(s, axis, -10.0, 10.0, 0.5, 1.0, 2.0);  // out (nose down / roll left)
    tiltTrip(s, axis, 10.0, 10.0, 0.5, 1.0, 2.0);   // and back
  }
  // Fast manual rotations (90-180 deg/s).
  s.move(z, 180.0, 90.0, 0.5);
  s.rest(1.0);
  s.move(z, -180.0, 90.0, 0.5);
  s.rest(1.0);
  s.move(z, 360.0, 180.0, 0.5);
  s.rest(1.0);
  s.move(z, -360.0, 180.0, 0.5);
  s.rest(2.0);
  tiltTrip(s, y, -20.0, 90.0, 0.15, 0.5, 1.0);
  tiltTrip(s, y, 20.0, 90.0, 0.15, 0.5, 1.0);
  tiltTrip(s, x, 30.0, 150.0, 0.15, 0.5, 1.0);
  tiltTrip(s, x, -30.0, 150.0, 0.15, 0.5, 1.0);
  s.rest(3.0);  // hover

  const double landing = s.end_s();
  pulses.push_back({landing, down});
  pulses.push_back({landing + kPulseGap_s, up});
  s.rest(kVertical_s + 10.0);  // descend, then rest on the ground

  Wobble w;
  w.on_s = takeoff + 1.0;  // airborne
  w.off_s = landing;       // calm before the descent
  w.sines = {{
      {{{1.5, 0.37, 0.3}, {0.8, 1.1, 1.9}, {0.3, 2.3, 4.1}}},   // roll
      {{{1.2, 0.29, 2.2}, {0.9, 0.83, 0.7}, {0.3, 1.9, 5.3}}},  // pitch
      {{{1.0, 0.13, 1.1}, {0.5, 0.61, 3.7}, {0.2, 1.7, 2.9}}},  // yaw
  }};
  auto p = std::make_unique<ScriptedProfile>("flight", heading_deg, std::move(s));
  p->setFlight(std::move(pulses), w);
  return p;
}

}  // namespace

std::vector<Eigen::Vector3d> tumblePoses_hpr_deg() {
  // Body (1,1,1)/sqrt(3) down: roll 45, pitch -atan(1/sqrt(2)).
  const double corner = std::atan(1.0 / std::sqrt(2.0)) / kDeg;  // 35.26 deg
  return {
      {0, 0, 0},          // level: +z down
      {0, 0, 45},         //
      {0, 0, 90},         // +y down
      {0, 0, 135},        //
      {0, 0, 180},        // +z up
      {0, 0, -135},       //
      {0, 0, -90},        // +y up
      {0, 0, -45},        //
      {0, 45, 0},         // nose up 45
      {0, 90, 0},         // +x up
      {0, -45, 0},        // nose down 45
      {0, -90, 0},        // +x down
      {0, -corner, 45},   // body (1,1,1) down
      {0, corner, -135},  // body (-1,-1,-1) down
      // Poses that couple body x and y (the accelerometer x-y non-orthogonality
      // of the +-Z boards is otherwise seen by the two corner poses only).
      {0, -45, 90},       // body (1,1,0) down
      {0, 45, -90},       // body (-1,-1,0) down
      {0, 45, 90},        // body (-1,1,0) down
      {0, -45, -90},      // body (1,-1,0) down
      {0, -corner, -45},  // body (1,-1,1) down
      {0, corner, 135},   // body (-1,1,-1) down
      {90, 0, 0},         // level, heading 90
  };
}

Eigen::Quaterniond quaternionFromHpr_deg(double heading_deg, double pitch_deg, double roll_deg) {
  return toEigen(
      normalized(axisAngle(unit(2), heading_deg * kDeg) * axisAngle(unit(1), pitch_deg * kDeg) *
                 axisAngle(unit(0), roll_deg * kDeg)));
}

Result<std::unique_ptr<MotionProfile>> makeMotionProfile(const std::string& name,
                                                         double initial_heading_deg) {
  if (!std::isfinite(initial_heading_deg)) {
    return Error{"motion profile '" + name +
                 "': initial heading must be a finite number of degrees"};
  }
  std::unique_ptr<MotionProfile> p;
  if (name == "static") {
    p = std::make_unique<ScriptedProfile>(name, initial_heading_deg, AttitudeScript{});
  } else if (name == "turntable") {
    p = std::make_unique<ScriptedProfile>(name, initial_heading_deg, turntableScript());
  } else if (name == "tumble") {
    p = std::make_unique<ScriptedProfile>(name, initial_heading_deg, tumbleScript());
  } else if (name == "flight") {
    p = flightProfile(initial_heading_deg);
  } else {
    std::string known;
    for (const std::string& n : motionProfileNames()) known += (known.empty() ? "" : ", ") + n;
    return Error{"unknown motion profile '" + name + "' (expected one of: " + known + ")"};
  }
  return p;
}

std::vector<std::string> motionProfileNames() {
  return {"static", "turntable", "tumble", "flight"};
}

Eigen::Vector3d headingPitchRoll_deg(const Eigen::Quaterniond& q_nb) {
  const Eigen::Matrix3d r = q_nb.normalized().toRotationMatrix();
  double heading = std::atan2(r(1, 0), r(0, 0)) / kDeg;
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0)) / kDeg;
  const double roll = std::atan2(r(2, 1), r(2, 2)) / kDeg;
  if (heading < 0.0) heading += 360.0;
  if (heading >= 360.0) heading -= 360.0;  // -tiny + 360 rounds to 360
  return {heading, pitch, roll};
}

}  // namespace rimu::sim
