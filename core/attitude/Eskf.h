// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An error-state Kalman filter for attitude (docs/attitude.md).
//
// Nominal state: q = q_nb (body -> NED, Hamilton, [w x y z]) and the gyro bias
// b_g [rad/s]. Error state dx = (dth, db) with the LOCAL (body-frame) angle
// error, q_true = q (x) Exp(dth) (Sola 2017, "Quaternion kinematics for the
// error-state Kalman filter", arXiv:1711.02508, sec. 5 and 7); 6x6 covariance P.
//
//   predict(gyr, dt):  w = gyr - b_g - R^T w_ie(latitude)
//                      q <- q (x) Exp(w dt)
//                      P <- F P F^T + Q,  F = [[R{w dt}^T, -I dt], [0, I]],
//                      Q = diag(arw^2 dt I, sb^2 dt I)            (Sola eq. 269-270)
//   updateGravity(acc): measurement g * a_lp/|a_lp| in body axes, a_lp the
//                      accelerometer low-passed in a gyro-propagated (almost
//                      inertial) frame so accelerations of a bounded velocity
//                      average out (idea of VQF, Laidig & Seel 2023, sec. 3.2);
//                      h = R^T (0, 0, -g), H = [ [h]x  0 ]; noise from a density,
//                      inflated with |  |a| - g | and the low-passed residual;
//                      gated by the Mahalanobis distance (chi^2, 2 dof).
//   updateMagHeading(mag): the heading of the horizontal field in the estimated
//                      NED frame against the declination; H = [ e_z^T R  0 ];
//                      the gain is projected on the vertical axis (Joseph form
//                      keeps P consistent for any gain), so the field never
//                      tilts the attitude. Rejected while the field norm or dip
//                      leaves the learned reference; a new homogeneous field is
//                      adopted after mag_new_field_s.
//   rest:              |gyr - lp| and |acc - lp| small for rest_time_s ->
//                      zero-rate update y = gyr - R^T w_ie = b_g + n,
//                      noise arw^2 / dt (white gyro noise).
//   reset (Sola sec. 7.2): q <- q (x) Exp(dth), b <- b + db,
//                      P <- G P G^T with G = blockdiag(I - [dth/2]x, I);
//                      once per sample: the sample's updates are processed one
//                      after the other on one error state dx (each innovation
//                      taken against the nominal state corrected by dx), which
//                      is then injected once (docs/attitude.md).
//
// Sample intervals come from the caller (timestamps); any rate works. No
// allocation, no exceptions; a NaN sample is ignored (counted).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::attitude {

struct EskfParams {
  // Gyro noise (Allan parameters, SI). Defaults: a consumer MEMS gyro
  // (LSM6DSx class: ~3.8 mdps/sqrt(Hz) = 0.23 deg/sqrt(h), hardware.md 2.1).
  double gyr_arw_radps_rthz = 6.6e-5;  // white noise density [rad/s/sqrt(Hz)] = ARW [rad/sqrt(s)]
  double gyr_bi_radps = 4.8e-5;        // bias instability [rad/s] (10 deg/h)
  double gyr_rrw_radps2_rthz = 2e-6;   // rate random walk [rad/s^2/sqrt(Hz)] = [rad/s/sqrt(s)]
  double bias_correlation_s = 100;     // the time over which BI acts as a random walk
  double bias_init_sigma_radps = 8.7e-3;  // 0.5 deg/s: unknown turn-on bias
  double bias_clip_radps = 0.035;         // |b_g| never exceeds 2 deg/s per axis
  // In motion the bias is not the bias at rest (g-sensitivity, vibration
  // rectification, self-heating): outside rest the bias may also wander by
  // bias_motion_sigma_radps over bias_motion_time_s (a random walk of density
  // sigma / sqrt(T); VQF's biasSigmaMotion 0.1 deg/s and biasForgettingTime
  // 100 s, Laidig & Seel 2023). 0 = the same model in motion as at rest.
  double bias_motion_sigma_radps = 0.0017;
  double bias_motion_time_s = 100;
  // Process noise that grows with the rate: scale-factor and misalignment
  // errors (~1 % for consumer MEMS) act like noise of density k |w|.
  double gyr_motion_noise_rthz = 0.005;  // k [1/sqrt(Hz)]

  // Gravity update.
  double acc_noise_mps2_rthz = 0.5;  // density of the non-gravity acceleration left after the LP
  double acc_lp_tau_s = 1.5;         // low-pass time constant in the almost-inertial frame
  double acc_norm_gain = 4.0;        // sigma grows by this x | |a_lp| - g | (per sqrt(Hz))
  double acc_gate_chi2 = 30.0;       // Mahalanobis gate (2 dof); 0 = no gate
  double acc_reject_max_s = 3.0;     // after this long rejected, accept again (recovery)

  // Magnetometer heading update.
  double mag_noise_rad_rthz = 0.5;    // heading noise density [rad/sqrt(Hz)]
  double mag_norm_tol = 0.10;         // disturbed when | |m| / ref - 1 | exceeds this
  double mag_dip_tol_rad = 0.1745;    // disturbed when |dip - ref| exceeds this (10 deg)
  double mag_ref_tau_s = 20.0;        // reference norm/dip learning time constant
  double mag_new_field_s = 20.0;      // a disturbed but steady field is adopted after this
  double mag_init_s = 2.0;            // initial heading = mean of the first samples over this time
  double mag_gate_chi2 = 0;           // heading innovation gate (1 dof); 0 = no gate
  double mag_gate_floor_rad = 0.035;  // gate on innov^2 > chi2 (H P H^T + floor^2): 2 deg
  double mag_reject_max_s = 10.0;     // after this long gated out, accept again
  double mag_bias_gain = 1.0;         // share of the optimal gain the heading update gives b_g
  double mag_min_horizontal = 0.2;    // skip when |m_h| / |m| is below this (near the pole)
  double declination_rad = 0;         // magnetic north east of true north

  // Rest detection (VQF defaults: 2 deg/s, 0.5 m/s^2 for 1.5 s).
  double rest_gyr_radps = 0.035;
  double rest_acc_mps2 = 0.5;
  double rest_time_s = 1.5;
  double rest_lp_tau_s = 0.5;
  double rest_noise_floor_radps_rthz = 0;  // added to arw in the zero-rate update

  // Environment.
  double latitude_rad = 0;
  bool earth_rate = false;  // latitude known: compensate Earth rotation at latitude_rad
  // 0: WGS-84 Somigliana at latitude_rad and height_m when earth_rate (the
  // latitude is known), else standard gravity 9.80665 m/s^2.
  double gravity_mps2 = 0;
  double height_m = 0;

  // Initial attitude uncertainty after init from acc + mag.
  double init_tilt_sigma_rad = 0.035;    // 2 deg
  double init_heading_sigma_rad = 0.17;  // 10 deg

  // Process noise from Allan parameters (SI): ARW [rad/sqrt(s)], BI [rad/s],
  // RRW [rad/s/sqrt(s)]; other fields keep their defaults.
  static EskfParams fromNoise(double arw_rad_rts, double bi_radps, double rrw_radps_rts);
  // Range check of every field; Error names the field and the accepted range.
  Status validate() const;
  // Sets the numeric field called name (as spelled above, SI) to v within its
  // range (rimu attitude --set NAME=VALUE); Error for an unknown name or a value
  // out of range.
  Status set(const std::string& name, double v);
  // The names set() accepts, in declaration order.
  static std::vector<std::string> names();
};

// What one step() did, for a smoother (Eskf::setTrace): the prediction from
// the previous posterior to this sample, x_pred = x_prev (+) (dq, 0) and
// P_pred = F P_prev F^T + Q with F = [[R{dq}^T, -I dt], [0, I]].
struct EskfStepTrace {
  bool propagated = false;  // false: no prediction (first sample, bad dt or gyro)
  double dt_s = 0;
  Eigen::Quaterniond dq = Eigen::Quaterniond::Identity();  // Exp(w dt)
  Eigen::Matrix<double, 6, 6> P_pred = Eigen::Matrix<double, 6, 6>::Zero();
};

struct EskfCounters {
  uint64_t predictions = 0, gravity_updates = 0, gravity_rejected = 0, mag_updates = 0,
           mag_rejected = 0, rest_updates = 0, nan_samples = 0;
};

class Eskf {
 public:
  using Vec3 = Eigen::Vector3d;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  explicit Eskf(const EskfParams& p = {});

  // Initialise from one accelerometer and (optionally, NaN = none)
  // magnetometer sample: tilt from acc, heading from the horizontal field.
  bool init(const Vec3& acc_mps2, const Vec3& mag_uT);
  bool initialised() const { return init_; }

  // One sample: predict with gyr over dt, then the updates the sample allows
  // (acc/mag may be NaN). Initialises on the first usable sample.
  void step(double dt_s, const Vec3& gyr_radps, const Vec3& acc_mps2, const Vec3& mag_uT);

  void predict(const Vec3& gyr_radps, double dt_s);
  void updateGravity(const Vec3& acc_mps2, double dt_s);
  void updateMagHeading(const Vec3& mag_uT, double dt_s);
  void updateRest(const Vec3& gyr_radps, double dt_s);

  const Eigen::Quaterniond& q_nb() const { return q_; }  // body -> NED
  const Vec3& gyroBias() const { return b_; }
  const Mat6& covariance() const { return P_; }
  bool rest() const { return rest_; }
  bool magDisturbed() const { return magDist_; }
  bool accRejected() const { return accRejected_; }
  double magRefNorm() const { return magRefNorm_; }
  double magRefDip_rad() const { return magRefDip_; }
  const EskfCounters& counters() const { return c_; }
  const EskfParams& params() const { return p_; }
  double gravity() const { return g_; }

  void setState(const Eigen::Quaterniond& q_nb, const Vec3& bias);
  // Keep lastStep() up to date (off by default: it copies P once per sample).
  void setTrace(bool on) { traceOn_ = on; }
  const EskfStepTrace& lastStep() const { return trace_; }

 private:
  void propagate(const Vec3& gyr, double dt);  // predict without mirrorP()
  // The updates of one sample: beginUpdates() takes R and clears dx_; each
  // fuse* adds its correction to dx_ (innovations against the nominal state
  // corrected by dx_); reset() injects dx_ once (Sola sec. 7.2) and makes P
  // symmetric again (the fuse* keep only its upper triangle up to date).
  void beginUpdates();
  void fuseRest(const Vec3& gyr, double dt);
  void fuseGravity(const Vec3& acc, double dt);
  void fuseMagHeading(const Vec3& mag, double dt);
  void reset();
  void mirrorP();  // lower triangle <- upper
  void setDipAnchor(double dip_rad);
  void detectRest(const Vec3& gyr, const Vec3& acc, double dt);

  EskfParams p_;
  bool init_ = false;
  bool traceOn_ = false;
  EskfStepTrace trace_;
  double g_ = 9.80665;
  Vec3 wie_n_ = Vec3::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Vec3 b_ = Vec3::Zero();
  Mat6 P_ = Mat6::Zero();
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();  // R(q) during the updates of a sample
  Eigen::Matrix<double, 6, 1> dx_ = Eigen::Matrix<double, 6, 1>::Zero();  // error state
  double sinDecl_ = 0, cosDecl_ = 1;
  double qTheta_ = 0, qBias_ = 0, qBiasMotion_ = 0;
  double accDt_ = 0,
         magDt_ = 0;  // time since the last acc / mag sample  // process noise densities^2
  // Gravity low-pass in the gyro-propagated frame.
  Eigen::Quaterniond qg_ = Eigen::Quaterniond::Identity();
  Vec3 accLpI_ = Vec3::Zero();
  bool accLpInit_ = false;
  double accRejectedFor_ = 0;
  bool accRejected_ = false;
  // Magnetic reference.
  double magRefNorm_ = 0, magRefDip_ = 0;
  double magCandNorm_ = 0, magCandDip_ = 0, magCandFor_ = 0;
  bool magRef_ = false, magDist_ = false;
  double dipAnchor_ = 0, dipAnchorCos_ = 1, dipAnchorSin_ = 0;  // within 0.01 rad of magRefDip_
  double magGatedFor_ = 0, magInitT_ = 0;
  uint64_t magInitN_ = 0;
  // Rest detection.
  Vec3 restGyrLp_ = Vec3::Zero(), restAccLp_ = Vec3::Zero();
  bool restLpInit_ = false;
  double restFor_ = 0;
  bool rest_ = false, restSeen_ = false;
  EskfCounters c_;
};

// Heading, pitch, roll [rad] (ZYX) of a body -> NED quaternion; heading in (-pi, pi].
Eigen::Vector3d headingPitchRoll(const Eigen::Quaterniond& q_nb);
// body -> ENU from body -> NED (the NED -> ENU rotation on the left).
Eigen::Quaterniond nedToEnu(const Eigen::Quaterniond& q_nb);
Eigen::Quaterniond enuToNed(const Eigen::Quaterniond& q_eb);

}  // namespace rimu::attitude
