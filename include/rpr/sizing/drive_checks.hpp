/// \file drive_checks.hpp
/// \brief Does a motion fit the drives? Every figure and check of drive sizing over a cycle of samples: peak and RMS
/// motor torque, speed, voltage, winding temperature, the gearbox's peak and mean cubic torque (of the torque through
/// the gear) and input speed, the joint limits (docs/tool.md, "Definitions"). The motor torques come from
/// rpr/sizing/transmission.hpp.
///
/// Two forms. check_drives() takes the samples at once. DriveCheckAccumulator takes them one at a time and keeps a
/// fixed amount of state whatever their number (a stream of 10^7 samples runs in constant memory); the periodic
/// thermal steady state needs the samples twice: the first pass finds the winding temperature at the start of the
/// steady cycle in closed form, the second integrates the cycle from it and finds the peak (next_pass()).
///
/// Everything here is in double: the checks are comparisons, not differentiable quantities.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rpr/algorithm/inverse_dynamics.hpp"
#include "rpr/algorithm/mass_matrix.hpp"
#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/sizing/transmission.hpp"

namespace rpr {

/// \brief The checks of a drive, in the order reported (docs/tool.md, "Definitions"); holding_torque is made by
/// holding_loads(), the others by the drive checks of a cycle.
enum class DriveCheckKind {
  peak_torque,           ///< max |M_D| vs motor.peak_torque
  rms_torque,            ///< RMS of M_D over the cycle vs motor.rated_torque
  max_speed,             ///< max |n qd| vs motor.max_speed
  voltage,               ///< max |R M_D / k_t + k_t n qd| vs motor.supply_voltage
  winding_temperature,   ///< peak winding temperature of the steady cycle vs motor.max_temperature
  gearbox_peak_torque,   ///< max |tau_gear|, the torque through the gear, vs gearbox.peak_torque
  gearbox_rated_torque,  ///< mean cubic torque through the gear vs gearbox.rated_torque
  gearbox_input_speed,   ///< max |n qd| vs gearbox.max_input_speed
  position,              ///< largest distance from the middle of the position range vs half the range
  velocity,              ///< max |qd| vs limits.velocity
  acceleration,          ///< max |qdd| vs limits.acceleration
  holding_torque,        ///< the static holding check (holding_loads()): max |G_j| / (|n| eta) vs motor.rated_torque
};

/// \brief The name of a check as the tool and the summary spell it: "peak_torque", "rms_torque", ...
inline const char* check_name(DriveCheckKind kind);

/// \brief One check: a value against its limit.
struct DriveCheck {
  DriveCheckKind kind = DriveCheckKind::peak_torque;
  double value = 0;   ///< the figure over the cycle, in the limit's unit
  double limit = 0;   ///< the rating
  double margin = 0;  ///< (limit - value) / limit
  bool ok = true;     ///< value <= limit
  /// When the value occurs (peak checks; the integral checks, RMS and mean cubic torque, have none).
  std::optional<double> time;
  /// \brief check_name(kind).
  const char* name() const { return check_name(kind); }
};

/// \brief The figures of one drive over the cycle, limits or not. Motor side unless said otherwise.
struct DriveFigures {
  double peak_torque = 0, peak_torque_time = 0;  ///< max |M_D| [N m] and the first time it occurs [s]
  double rms_torque = 0;                         ///< sqrt(integral of M_D^2 dt / duration) [N m]
  double peak_speed = 0;                         ///< max |n qd| [rad/s]
  double peak_power = 0, peak_power_time = 0;    ///< max |M_D n qd| [W] and the first time it occurs [s]
  double regenerated_energy = 0;                 ///< integral of max(0, -M_D n qd) dt per cycle [J], >= 0
  double peak_joint_torque = 0;                  ///< max |tau|, joint side, rotor and friction included [N m or N]
  /// max |tau_gear|: the torque through the gear, tau less the rotor's n^2 I_rho qdd and the friction (gear_torques())
  /// [N m or N]
  double peak_gear_torque = 0;
  /// (integral |qd| |tau_gear|^3 dt / integral |qd| dt)^(1/3); time-weighted, (integral |tau_gear|^3 dt /
  /// duration)^(1/3), where the joint does not move over the cycle [N m or N]
  double mean_cubic_gear_torque = 0;
  double min_position = 0, max_position = 0;  ///< joint side [rad or m]
  double peak_velocity = 0;                   ///< max |qd| [rad/s or m/s]
  double peak_acceleration = 0;               ///< max |qdd| [rad/s^2 or m/s^2]
  std::optional<double> rms_current;          ///< rms_torque / k_t [A] (needs torque_constant)
  std::optional<double> peak_current;         ///< peak_torque / k_t [A] (needs torque_constant)
  std::optional<double> peak_voltage;         ///< max |R M_D / k_t + k_t n qd| [V] (needs resistance, torque_constant)
  std::optional<double> copper_loss_energy;   ///< integral of R (M_D / k_t)^2 dt per cycle [J] (needs the same)
  /// Peak winding temperature of the steady cycle [deg C] (needs resistance, torque_constant, thermal_resistance,
  /// thermal_time_constant).
  std::optional<double> peak_winding_temperature;
  /// The winding temperature at the start of the steady cycle [deg C] (the same ratings).
  std::optional<double> start_winding_temperature;
  /// max over the cycle of (M_jj(q) - I_rho n^2) / (I_rho n^2) (needs rotor_inertia > 0).
  std::optional<double> inertia_ratio;
};

/// \brief Calls \p f(name, value) for every figure of \p figures, in the order reported by the tool's summary and the
/// Python package ("peak_torque", "peak_torque_time", "rms_torque", ...: the member names): value is a double, or a
/// std::optional<double> for the figures that need ratings.
/// \param figures the figures of one drive.
/// \param f called once per figure.
template <typename F> void for_each_figure(const DriveFigures& figures, F&& f);

/// \brief The figures and the checks of one drive.
struct DriveReport {
  DriveFigures figures;
  std::vector<DriveCheck> checks;  ///< only those whose ratings are given, in the order of DriveCheckKind
  /// \brief Whether every check passes (true without checks).
  bool fits() const;
};

/// \brief The failing check with the largest value / limit, and its drive (0, 1, 2).
struct WorstCheck {
  int drive = 0;
  DriveCheck check;
};

/// \brief The outcome of the drive checks over one cycle.
struct DriveCheckReport {
  std::array<DriveReport, 3> drives;  ///< drives[0] moves joint 1
  double duration = 0;                ///< of the cycle, the dwell included [s]
  std::size_t samples = 0;            ///< samples given (per pass; the dwell's are not counted)
  /// \brief Whether every check of every drive passes.
  bool fits() const;
  /// \brief The failing check with the largest value / limit (none if everything fits).
  std::optional<WorstCheck> worst() const;
};

/// \brief How the cycle is formed from the samples.
struct DriveCheckOptions {
  /// Seconds at rest at the last sample's position after the motion (>= 0): the holding torque there counts in the
  /// RMS torque, the energies and the heat.
  double dwell = 0;
  /// The friction sign of the inverse dynamics where the accumulator computes tau (exact: sgn 0 = 0).
  FrictionSign friction = FrictionSign::exact;
  /// Whether the figures of the whole cycle are formed, with their checks: the RMS torque and current, the energies,
  /// the gearbox's mean cubic torque and the winding temperature (rms_torque, winding_temperature,
  /// gearbox_rated_torque). Without them only the figures and checks of single instants are (the peaks, the speeds,
  /// the voltage, the position range), at less cost per sample: the figures left out stay 0 or empty.
  bool cycle_figures = true;
};

/// \brief The winding temperature rise theta = T - T_amb over one interval of the first-order thermal model with
/// the copper loss P linear in time: exactly.
///
/// \f[ \dot\theta = (R_{th} P(t) - \theta) / \tau_{th}, \quad P(t) = P_0 + s\,(t - t_0), \quad s = (P_1 - P_0)/h \f]
/// \f[ \theta(t_0 + h) = E\,\theta_0 + R_{th} \left[ (1 - g) P_1 + (g - E) P_0 \right], \quad E = e^{-h/\tau_{th}},
///     \quad g = (1 - E)\,\tau_{th} / h \f]
/// (g -> 1 as h -> 0: the interval adds nothing). Non-finite input: a NaN gives NaN; an infinite \p h gives the
/// steady state R_th P1 (the whole transient has passed).
/// \param theta0 the rise at the start of the interval [K].
/// \param p0 copper loss at the start [W].
/// \param p1 copper loss at the end [W].
/// \param h the interval [s], >= 0.
/// \param r_th thermal resistance [K/W].
/// \param tau_th thermal time constant [s], > 0.
inline double thermal_step(double theta0, double p0, double p1, double h, double r_th, double tau_th);

/// \brief The largest temperature rise over one interval of thermal_step(): at its ends, or inside it where the
/// temperature turns, theta = R_th P(t*) (the model's dtheta/dt = 0).
///
/// \f[ \theta_{max} = \max(\theta_0, \theta_1, R_{th} P(t^*)), \quad
///     t^* = t_0 - \tau_{th} \ln\frac{R_{th} s\,\tau_{th}}{\theta_0 - R_{th}(P_0 - s\,\tau_{th})} \f]
/// the inner maximum counting only where dtheta/dt changes from > 0 to < 0 inside the interval; the logarithm is taken
/// as log1p of its argument minus 1, \f$(R_{th} P_0 - \theta_0) / (\theta_0 - R_{th}(P_0 - s\,\tau_{th}))\f$, which
/// keeps its digits where the argument is near 1 (a loss that changes fast). Parameters as
/// thermal_step(); \p theta1 is its result. Non-finite input: a NaN or an infinity in \p theta0, \p theta1, \p p0 or
/// \p p1 gives a non-finite result.
inline double thermal_peak(double theta0, double theta1, double p0, double p1, double h, double r_th, double tau_th);

namespace detail {

/// \brief The figures and checks of one drive, a sample at a time: the body of DriveCheckAccumulator for one drive,
/// and of the drive selection's per-joint check (rpr/sizing/selection.hpp), which feeds it one joint's loads.
class SingleDriveAccumulator {
 public:
  /// \brief What goes wrong with a sample (the caller names the sample).
  enum class Overflow { none, motor_torque, loads };

  /// \brief Takes the drive's ratio, efficiency, rotor and ratings, and whether the cycle's figures are formed
  /// (DriveCheckOptions::cycle_figures).
  void configure(const rpr::Drive<double>& p, bool cycle_figures) {
    cycle_ = cycle_figures;
    n_ = p.gear_ratio;
    eta_ = p.efficiency;
    reflected_rotor_ = p.rotor_inertia * p.gear_ratio * p.gear_ratio;
    const MotorRating& m = p.motor;
    has_current_ = m.torque_constant.has_value();
    if (has_current_) kt_ = *m.torque_constant;
    has_copper_ = has_current_ && m.resistance.has_value();
    has_heat_ = cycle_ && has_copper_ && m.thermal_resistance && m.thermal_time_constant;
    if (m.resistance) r_ = *m.resistance;
    if (has_heat_) {
      r_th_ = *m.thermal_resistance;
      tau_th_ = *m.thermal_time_constant;
    }
  }
  bool has_heat() const { return has_heat_; }
  /// \brief n^2 I_rho: whether the inertia ratio needs M(q).
  double reflected_rotor() const { return reflected_rotor_; }

  /// \brief One sample of the joint: \p motor_side is the rotor's n^2 I_rho qdd with the friction F(qd), \p tau the
  /// joint-side force; \p m_jj the mass matrix's diagonal entry (read only where the rotor has inertia, pass 1).
  /// \param h the interval since the previous sample (0 for the first).
  Overflow add(double t, double h, bool first, int pass, double q, double qd, double qdd, double tau,
               double motor_side, double m_jj);

  /// \brief The end of pass 1 over a cycle of \p duration: the integral figures.
  void finish_cycle(double duration);
  /// \brief After pass 1: the rise over the cycle from 0 gives the start temperature of the steady cycle.
  void start_steady_cycle(double duration) {
    if (has_heat_) theta_start_ = theta_ / -std::expm1(-duration / tau_th_);
  }
  /// \brief After pass 2: the winding temperatures, from the ambient temperature \p ambient.
  void finish_heat(double ambient) {
    if (!has_heat_) return;
    f_.peak_winding_temperature = ambient + theta_peak_;
    f_.start_winding_temperature = ambient + theta_start_;
  }
  const DriveFigures& figures() const { return f_; }
  /// \brief The integral of M_D^2 dt so far (pass 1): it only grows, so it bounds the RMS torque from below early.
  double torque_square_integral() const { return int_m2_; }
  /// \brief The motor torque M_D of the last sample of pass 1 [N m].
  double last_motor_torque() const { return m_; }

  /// \brief The checks of the drive's ratings \p p and the joint's limits \p lim against the figures, in the order of
  /// DriveCheckKind; a margin that overflows throws Error naming drive \p j + 1.
  DriveReport report(const rpr::Drive<double>& p, const JointLimit& lim, int j) const;

 private:
  /// The cycle's part of add() (DriveCheckOptions::cycle_figures): the integrals and, on pass 2, the winding
  /// temperature. \return false where a square or cube of the sample overflows.
  bool add_to_cycle(double h, bool first, int pass, double m, double power, double gear_abs, double speed_abs);

  double n_ = 1, eta_ = 1, reflected_rotor_ = 0;
  bool cycle_ = true, has_current_ = false, has_copper_ = false, has_heat_ = false;
  double kt_ = 1, r_ = 0, r_th_ = 0, tau_th_ = 1;
  double m_jj_max_ = -std::numeric_limits<double>::infinity();  ///< the largest M_jj of pass 1
  // the previous sample
  double m_ = 0, m2_ = 0, cubic_ = 0, cubic_time_ = 0, speed_abs_ = 0, copper_ = 0, regen_ = 0;
  // integrals
  double int_m2_ = 0, int_cubic_ = 0, int_cubic_time_ = 0, int_speed_abs_ = 0, int_copper_ = 0, int_regen_ = 0;
  // thermal: pass 1, the rise over the cycle from 0; pass 2, the rise and its peak
  double theta_ = 0, theta_start_ = 0, theta_peak_ = 0;
  DriveFigures f_;
};

}  // namespace detail

/// \brief The drive checks of a cycle, fed one sample at a time, in constant memory.
///
/// Use:
/// \code
/// rpr::DriveCheckAccumulator<1> acc(model, options);
/// do {
///   for (const auto& s : samples) acc.add(s.t, s.q, s.qd, s.qdd);  // the same samples on every pass
/// } while (acc.next_pass());
/// const rpr::DriveCheckReport report = acc.report();
/// \endcode
/// A second pass is asked for only where a winding temperature is computed (some drive has resistance,
/// torque_constant, thermal_resistance and thermal_time_constant): the first pass finds the temperature at the start
/// of the steady cycle, theta* = C / (1 - e^{-T/tau_th}) with C the rise over one cycle from theta = 0 (the model is
/// linear in theta), the second integrates the cycle from theta* and takes its peak. Every integral is taken by the
/// trapezoidal rule over the samples, the thermal model exactly between them with P linear (thermal_step()).
///
/// Non-finite input: a sample whose t, q, qd, qdd or tau is not finite, a time not after the previous one, or a
/// computed torque that overflows, throws rpr::Error naming the sample (its index and time) and the quantity.
/// \tparam N the scheme.
template <int N> class DriveCheckAccumulator {
 public:
  /// \brief Starts the first pass.
  /// \param model the manipulator with its drives' ratings and joint limits (copied).
  /// \param options the dwell and the friction sign.
  /// \throws ParameterError if options.dwell is negative or not finite.
  explicit DriveCheckAccumulator(const Model<double, N>& model, const DriveCheckOptions& options = {});

  /// \brief One sample; the joint-side forces by inverse dynamics, tau = M qdd + C qd + G + F (options.friction).
  /// \param t time [s], increasing from sample to sample.
  /// \param q joint positions.
  /// \param qd joint velocities.
  /// \param qdd joint accelerations.
  template <typename Q, typename Qd, typename Qdd>
  void add(double t, const Eigen::MatrixBase<Q>& q, const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Qdd>& qdd);

  /// \brief One sample with its joint-side forces already computed (e.g. the rows of a loads table). The torque
  /// through each gear is tau less the rotor's n^2 I_rho qdd and the friction F(qd) with options.friction
  /// (gear_torques()).
  /// \param t time [s], increasing from sample to sample.
  /// \param q joint positions.
  /// \param qd joint velocities.
  /// \param qdd joint accelerations.
  /// \param tau joint-side generalized forces [N m, N, N m].
  template <typename Q, typename Qd, typename Qdd, typename Tau>
  void add(double t, const Eigen::MatrixBase<Q>& q, const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Qdd>& qdd,
           const Eigen::MatrixBase<Tau>& tau);

  /// \brief Ends the pass (the dwell is added here). Returns true if the same samples must be added once more.
  /// \throws Error if the cycle has no duration (one sample and no dwell), or if a second pass did not repeat the
  ///         first one's samples (their count and last time).
  bool next_pass();

  /// \brief 1 during the first pass, 2 during the second.
  int pass() const { return pass_; }

  /// \brief The figures and checks; only after next_pass() returned false.
  /// \throws Error if the passes are not done, or if a check's margin overflows (a value more than about 1e308 times
  ///         its limit; the message names the drive and the check).
  DriveCheckReport report() const;

 private:
  /// Whether this sample's inertia ratio is formed (pass 1, with a rotor inertia): it needs M's diagonal.
  bool needs_mass_diagonal() const { return pass_ == 1 && needs_mass_matrix_; }
  /// The diagonal of M(q) where needs_mass_diagonal(), else zero.
  Vector3d mass_diagonal(const Vector3d& q) const;
  void add_checked(double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd, const Vector3d& tau,
                   const Vector3d& m_diagonal);
  void add_sample(double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd, const Vector3d& tau,
                  bool first, const Vector3d& m_diagonal);
  void finish_cycle();
  [[noreturn]] void fail(double t, const std::string& what) const;

  Model<double, N> model_;
  DriveCheckOptions options_;
  bool needs_mass_matrix_ = false, needs_heat_ = false, done_ = false;
  int pass_ = 1;
  std::size_t count_ = 0, first_pass_count_ = 0;
  double t_first_ = 0, t_prev_ = 0, first_pass_t_last_ = 0;
  Vector3d q_last_{Vector3d::Zero()};
  std::array<detail::SingleDriveAccumulator, 3> d_{};
};

/// \brief The drive checks of the cycle formed by \p samples (and options.dwell): DriveCheckAccumulator over them.
///
/// Each sample has members t, q, qd, qdd (e.g. rpr::MotionSample). Non-finite input: rpr::Error naming the sample,
/// as DriveCheckAccumulator::add().
/// \param model the manipulator with its drives' ratings and joint limits.
/// \param samples the motion, in time order (at least two samples, or one and a dwell).
/// \param options the dwell and the friction sign.
template <int N, typename Samples>
DriveCheckReport check_drives(const Model<double, N>& model, const Samples& samples,
                              const DriveCheckOptions& options = {});

/// \brief A sample of a motion: time, joint positions, velocities and accelerations.
struct MotionSample {
  double t = 0;
  Vector3d q{Vector3d::Zero()}, qd{Vector3d::Zero()}, qdd{Vector3d::Zero()};
};

// ---- implementation ------------------------------------------------------------------------------------------------

inline const char* check_name(DriveCheckKind kind) {
  static constexpr const char* names[] = {
      "peak_torque",         "rms_torque",           "max_speed",           "voltage",  "winding_temperature",
      "gearbox_peak_torque", "gearbox_rated_torque", "gearbox_input_speed", "position", "velocity",
      "acceleration",        "holding_torque"};
  const auto k = static_cast<std::size_t>(kind);
  return k < std::size(names) ? names[k] : "unknown";
}

template <typename F> void for_each_figure(const DriveFigures& x, F&& f) {
  // A figure added to DriveFigures must be added here too: its size counts the members.
  static_assert(sizeof(DriveFigures) == 14 * sizeof(double) + 7 * sizeof(std::optional<double>),
                "for_each_figure() visits every member of DriveFigures");
  f("peak_torque", x.peak_torque);
  f("peak_torque_time", x.peak_torque_time);
  f("rms_torque", x.rms_torque);
  f("peak_speed", x.peak_speed);
  f("peak_power", x.peak_power);
  f("peak_power_time", x.peak_power_time);
  f("regenerated_energy", x.regenerated_energy);
  f("peak_joint_torque", x.peak_joint_torque);
  f("peak_gear_torque", x.peak_gear_torque);
  f("mean_cubic_gear_torque", x.mean_cubic_gear_torque);
  f("min_position", x.min_position);
  f("max_position", x.max_position);
  f("peak_velocity", x.peak_velocity);
  f("peak_acceleration", x.peak_acceleration);
  f("rms_current", x.rms_current);
  f("peak_current", x.peak_current);
  f("peak_voltage", x.peak_voltage);
  f("copper_loss_energy", x.copper_loss_energy);
  f("peak_winding_temperature", x.peak_winding_temperature);
  f("start_winding_temperature", x.start_winding_temperature);
  f("inertia_ratio", x.inertia_ratio);
}

inline bool DriveReport::fits() const {
  for (const DriveCheck& c : checks)
    if (!c.ok) return false;
  return true;
}

inline bool DriveCheckReport::fits() const {
  for (const DriveReport& d : drives)
    if (!d.fits()) return false;
  return true;
}

inline std::optional<WorstCheck> DriveCheckReport::worst() const {
  std::optional<WorstCheck> w;
  for (int j = 0; j < 3; ++j)
    for (const DriveCheck& c : drives[static_cast<std::size_t>(j)].checks)
      if (!c.ok && (!w || c.margin < w->check.margin)) w = WorstCheck{j, c};
  return w;
}

inline double thermal_step(double theta0, double p0, double p1, double h, double r_th, double tau_th) {
  if (h <= 0) return theta0;
  const double x = h / tau_th;
  const double one_minus_E = -std::expm1(-x);
  // 1 - g = 1 - (1 - E) / x: its series where the subtraction would cancel (x/2 - x^2/6 + x^3/24 - x^4/120, the next
  // term x^5/720 below 1e-18 of it for x < 1e-3).
  const double one_minus_g =
      x < 1e-3 ? x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x / 120.0))) : 1.0 - one_minus_E / x;
  // (1 - g) P1 + (g - E) P0 = (1 - E) P0 + (1 - g)(P1 - P0): a constant loss adds R_th P (1 - E) exactly.
  return std::exp(-x) * theta0 + r_th * (one_minus_E * p0 + one_minus_g * (p1 - p0));
}

inline double thermal_peak(double theta0, double theta1, double p0, double p1, double h, double r_th, double tau_th) {
  const double sum = theta0 + theta1 + p0 + p1;
  if (!std::isfinite(sum)) return sum;  // NaN or infinite, as the input
  double peak = std::max(theta0, theta1);
  // dtheta/dt = (R_th P - theta) / tau_th: rising at the start and falling at the end means a turn inside.
  if (h > 0 && theta0 < r_th * p0 && theta1 > r_th * p1) {
    const double s = (p1 - p0) / h;
    const double rise = r_th * p0 - theta0;     // > 0: warming at the start
    const double D = r_th * s * tau_th - rise;  // theta0 - R_th (P0 - s tau_th)
    const double ratio_minus_one = rise / D;    // the logarithm's argument minus 1, without cancellation
    if (ratio_minus_one > -1 && ratio_minus_one < 0) {
      const double u = std::min(std::max(-tau_th * std::log1p(ratio_minus_one), 0.0), h);
      peak = std::max(peak, r_th * (p0 + s * u));
    }
  }
  return peak;
}

namespace detail {

inline SingleDriveAccumulator::Overflow SingleDriveAccumulator::add(double t, double h, bool first, int pass, double q,
                                                                    double qd, double qdd, double tau,
                                                                    double motor_side, double m_jj) {
  // The rotor's inertia and the friction act on the motor side; only the rest passes through the gear.
  const double through_gear = tau - motor_side;
  const double m = motor_side / n_ + gear_input_torque(through_gear, qd, n_, eta_);
  const double speed = n_ * qd;
  const double power = m * speed;
  if (!std::isfinite(m) || !std::isfinite(power)) return Overflow::motor_torque;
  const double a = std::abs(through_gear);
  const double speed_abs = std::abs(qd);
  if (cycle_ && !add_to_cycle(h, first, pass, m, power, a, speed_abs)) return Overflow::loads;
  if (pass == 2) return Overflow::none;  // only the winding temperature
  if (first) {
    f_.peak_torque_time = f_.peak_power_time = t;
    f_.min_position = f_.max_position = q;
  }
  m_ = m;
  if (std::abs(m) > f_.peak_torque) {
    f_.peak_torque = std::abs(m);
    f_.peak_torque_time = t;
  }
  f_.peak_speed = std::max(f_.peak_speed, std::abs(speed));
  if (std::abs(power) > f_.peak_power) {
    f_.peak_power = std::abs(power);
    f_.peak_power_time = t;
  }
  f_.peak_joint_torque = std::max(f_.peak_joint_torque, std::abs(tau));
  f_.peak_gear_torque = std::max(f_.peak_gear_torque, a);
  f_.min_position = std::min(f_.min_position, q);
  f_.max_position = std::max(f_.max_position, q);
  f_.peak_velocity = std::max(f_.peak_velocity, speed_abs);
  f_.peak_acceleration = std::max(f_.peak_acceleration, std::abs(qdd));
  if (has_copper_) {
    const double v = std::abs(r_ * (m / kt_) + kt_ * speed);
    f_.peak_voltage = std::max(f_.peak_voltage.value_or(0.0), v);
  }
  m_jj_max_ = std::max(m_jj_max_, m_jj);
  return Overflow::none;
}

inline bool SingleDriveAccumulator::add_to_cycle(double h, bool first, int pass, double m, double power,
                                                 double gear_abs, double speed_abs) {
  const double current = m / kt_;
  const double copper = r_ * current * current;
  const double cubic_time = gear_abs * gear_abs * gear_abs;
  const double cubic = speed_abs * cubic_time;
  if (!std::isfinite(m * m) || !std::isfinite(copper) || !std::isfinite(cubic_time) || !std::isfinite(cubic))
    return false;
  if (pass == 2) {
    // Only the winding temperature, from the start temperature of the steady cycle.
    if (has_heat_) {
      if (first) {
        theta_ = theta_start_;
        theta_peak_ = theta_;
      } else {
        const double theta1 = thermal_step(theta_, copper_, copper, h, r_th_, tau_th_);
        theta_peak_ = std::max(theta_peak_, thermal_peak(theta_, theta1, copper_, copper, h, r_th_, tau_th_));
        theta_ = theta1;
      }
    }
    copper_ = copper;
    return true;
  }
  const double m2 = m * m;
  const double regen = std::max(0.0, -power);
  if (!first) {
    const double half = 0.5 * h;
    int_m2_ += half * (m2_ + m2);
    int_cubic_ += half * (cubic_ + cubic);
    int_cubic_time_ += half * (cubic_time_ + cubic_time);
    int_speed_abs_ += half * (speed_abs_ + speed_abs);
    int_copper_ += half * (copper_ + copper);
    int_regen_ += half * (regen_ + regen);
    if (has_heat_) theta_ = thermal_step(theta_, copper_, copper, h, r_th_, tau_th_);
  }
  m2_ = m2;
  cubic_ = cubic;
  cubic_time_ = cubic_time;
  speed_abs_ = speed_abs;
  copper_ = copper;
  regen_ = regen;
  return true;
}

inline void SingleDriveAccumulator::finish_cycle(double duration) {
  if (has_current_) f_.peak_current = f_.peak_torque / kt_;
  // (M_jj - I n^2) / (I n^2) rises with M_jj: its largest value is the largest M_jj's.
  if (reflected_rotor_ > 0) f_.inertia_ratio = (m_jj_max_ - reflected_rotor_) / reflected_rotor_;
  if (!cycle_) return;
  f_.rms_torque = std::sqrt(int_m2_ / duration);
  f_.regenerated_energy = int_regen_;
  f_.mean_cubic_gear_torque =
      int_speed_abs_ > 0 ? std::cbrt(int_cubic_ / int_speed_abs_) : std::cbrt(int_cubic_time_ / duration);
  if (has_current_) {
    f_.rms_current = f_.rms_torque / kt_;
    if (has_copper_) f_.copper_loss_energy = int_copper_;
  }
}

inline DriveReport SingleDriveAccumulator::report(const rpr::Drive<double>& p, const JointLimit& lim, int j) const {
  DriveReport out;
  const DriveFigures& f = f_;
  out.figures = f;
  auto check = [&](DriveCheckKind kind, double value, double limit, std::optional<double> time) {
    const double margin = (limit - value) / limit;
    if (!std::isfinite(margin))
      throw Error("drive checks: drive " + std::to_string(j + 1) + " " + check_name(kind) + ": the value " +
                  detail::format_number(value) + " against the limit " + detail::format_number(limit) +
                  " overflows the margin");
    out.checks.push_back(DriveCheck{kind, value, limit, margin, value <= limit, time});
  };
  const MotorRating& m = p.motor;
  const GearboxRating& g = p.gearbox;
  if (m.peak_torque) check(DriveCheckKind::peak_torque, f.peak_torque, *m.peak_torque, f.peak_torque_time);
  if (m.rated_torque && cycle_) check(DriveCheckKind::rms_torque, f.rms_torque, *m.rated_torque, std::nullopt);
  if (m.max_speed) check(DriveCheckKind::max_speed, f.peak_speed, *m.max_speed, std::nullopt);
  if (m.supply_voltage && f.peak_voltage)
    check(DriveCheckKind::voltage, *f.peak_voltage, *m.supply_voltage, std::nullopt);
  if (m.max_temperature && f.peak_winding_temperature)
    check(DriveCheckKind::winding_temperature, *f.peak_winding_temperature, *m.max_temperature, std::nullopt);
  if (g.peak_torque) check(DriveCheckKind::gearbox_peak_torque, f.peak_gear_torque, *g.peak_torque, std::nullopt);
  if (g.rated_torque && cycle_)
    check(DriveCheckKind::gearbox_rated_torque, f.mean_cubic_gear_torque, *g.rated_torque, std::nullopt);
  if (g.max_input_speed) check(DriveCheckKind::gearbox_input_speed, f.peak_speed, *g.max_input_speed, std::nullopt);
  if (lim.has_position_range()) {
    const double middle = 0.5 * (lim.lower + lim.upper), half = 0.5 * (lim.upper - lim.lower);
    check(DriveCheckKind::position, std::max(f.max_position - middle, middle - f.min_position), half, std::nullopt);
  }
  if (std::isfinite(lim.velocity)) check(DriveCheckKind::velocity, f.peak_velocity, lim.velocity, std::nullopt);
  if (std::isfinite(lim.acceleration))
    check(DriveCheckKind::acceleration, f.peak_acceleration, lim.acceleration, std::nullopt);
  return out;
}

}  // namespace detail

template <int N>
DriveCheckAccumulator<N>::DriveCheckAccumulator(const Model<double, N>& model, const DriveCheckOptions& options)
    : model_(model), options_(options) {
  if (!std::isfinite(options.dwell) || options.dwell < 0)
    throw ParameterError("dwell", "must be a finite number >= 0 (got " + detail::format_number(options.dwell) + ")");
  for (int j = 0; j < 3; ++j) {
    detail::SingleDriveAccumulator& d = d_[static_cast<std::size_t>(j)];
    d.configure(model.parameters().drives[static_cast<std::size_t>(j)], options.cycle_figures);
    needs_mass_matrix_ = needs_mass_matrix_ || d.reflected_rotor() > 0;
    needs_heat_ = needs_heat_ || d.has_heat();
  }
}

template <int N> void DriveCheckAccumulator<N>::fail(double t, const std::string& what) const {
  throw Error("drive checks: sample " + std::to_string(count_ + 1) + " (t = " + detail::format_number(t) +
              " s): " + what);
}

template <int N>
template <typename Q, typename Qd, typename Qdd>
void DriveCheckAccumulator<N>::add(double t, const Eigen::MatrixBase<Q>& q_arg, const Eigen::MatrixBase<Qd>& qd_arg,
                                   const Eigen::MatrixBase<Qdd>& qdd_arg) {
  const auto& q = detail::vector3_arg<double>(q_arg);
  const auto& qd = detail::vector3_arg<double>(qd_arg);
  const auto& qdd = detail::vector3_arg<double>(qdd_arg);
  // inverse_dynamics() with the mass matrix kept: its diagonal gives the inertia ratio without a second evaluation.
  const detail::MassAndBias<double> r = detail::mass_and_bias(model_, q, qd, options_.friction);
  const Vector3d tau = detail::mass_matrix_times<N>(r.mass, qdd) + r.bias;
  add_checked(t, q, qd, qdd, tau,
              needs_mass_diagonal() ? Vector3d(r.mass.m11, r.mass.m22, r.mass.m33) : Vector3d::Zero());
}

template <int N>
template <typename Q, typename Qd, typename Qdd, typename Tau>
void DriveCheckAccumulator<N>::add(double t, const Eigen::MatrixBase<Q>& q_arg, const Eigen::MatrixBase<Qd>& qd_arg,
                                   const Eigen::MatrixBase<Qdd>& qdd_arg, const Eigen::MatrixBase<Tau>& tau_arg) {
  const auto& q = detail::vector3_arg<double>(q_arg);
  const auto& qd = detail::vector3_arg<double>(qd_arg);
  const auto& qdd = detail::vector3_arg<double>(qdd_arg);
  const auto& tau = detail::vector3_arg<double>(tau_arg);
  add_checked(t, q, qd, qdd, tau, mass_diagonal(q));
}

template <int N> Vector3d DriveCheckAccumulator<N>::mass_diagonal(const Vector3d& q) const {
  if (!needs_mass_diagonal()) return Vector3d::Zero();
  return mass_matrix(model_, q).diagonal();
}

template <int N>
void DriveCheckAccumulator<N>::add_checked(double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd,
                                           const Vector3d& tau, const Vector3d& m_diagonal) {
  if (done_) throw Error("drive checks: add() after the last pass (next_pass() returned false)");
  if (!std::isfinite(t)) fail(t, "t is not finite");
  if (count_ > 0 && !(t > t_prev_))
    fail(t, "t is not after the previous sample's (" + detail::format_number(t_prev_) + " s)");
  // A sum is finite only if every term is (a NaN or an infinity carries through); where it is not, the entries say.
  if (!std::isfinite((q.sum() + qd.sum()) + (qdd.sum() + tau.sum()))) {
    const char* names[4] = {"q", "qd", "qdd", "tau"};
    const Vector3d* vectors[4] = {&q, &qd, &qdd, &tau};
    for (int v = 0; v < 4; ++v)
      for (int j = 0; j < 3; ++j)
        if (!std::isfinite((*vectors[v])(j)))
          fail(t, std::string(names[v]) + "[" + std::to_string(j) + "] is not finite (" +
                      detail::format_number((*vectors[v])(j)) + ")");
  }
  add_sample(t, q, qd, qdd, tau, count_ == 0, m_diagonal);
  ++count_;
}

template <int N>
void DriveCheckAccumulator<N>::add_sample(double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd,
                                          const Vector3d& tau, bool first, const Vector3d& m_diagonal) {
  const double h = first ? 0.0 : t - t_prev_;
  // The rotor's inertia and the friction act on the motor side; only the rest passes through the gear.
  const Vector3d motor_side =
      model_.coefficients().rotor.cwiseProduct(qdd) + friction_torque(model_, qd, options_.friction);
  for (int j = 0; j < 3; ++j) {
    const detail::SingleDriveAccumulator::Overflow o = d_[static_cast<std::size_t>(j)].add(
        t, h, first, pass_, q(j), qd(j), qdd(j), tau(j), motor_side(j), m_diagonal(j));
    if (o == detail::SingleDriveAccumulator::Overflow::motor_torque)
      fail(t, "the motor torque or power of drive " + std::to_string(j + 1) + " overflow (tau[" + std::to_string(j) +
                  "] = " + detail::format_number(tau(j)) + ")");
    if (o == detail::SingleDriveAccumulator::Overflow::loads)
      fail(t, "the loads of drive " + std::to_string(j + 1) + " overflow (tau[" + std::to_string(j) +
                  "] = " + detail::format_number(tau(j)) + ")");
  }
  if (first) t_first_ = t;
  t_prev_ = t;
  q_last_ = q;
}

template <int N> bool DriveCheckAccumulator<N>::next_pass() {
  if (done_) throw Error("drive checks: next_pass() after the last pass");
  if (count_ == 0) throw Error("drive checks: no samples");
  if (pass_ == 2 && (count_ != first_pass_count_ || t_prev_ != first_pass_t_last_))
    throw Error("drive checks: the second pass must add the samples of the first (" +
                std::to_string(first_pass_count_) + " samples up to t = " + detail::format_number(first_pass_t_last_) +
                " s; got " + std::to_string(count_) + " up to t = " + detail::format_number(t_prev_) + " s)");
  const std::size_t counted = count_;
  const double t_last = t_prev_;
  if (options_.dwell > 0) {
    // At rest at the last position: qd = qdd = 0, so tau = G(q) (friction is 0 at rest with either sign).
    const Vector3d rest = Vector3d::Zero();
    const Vector3d tau = inverse_dynamics(model_, q_last_, rest, rest, options_.friction);
    const Vector3d q = q_last_;
    // The jump from the last sample to rest is an interval of zero length; the rest then lasts the dwell.
    const Vector3d m_diagonal = mass_diagonal(q);
    add_sample(t_last, q, rest, rest, tau, false, m_diagonal);
    add_sample(t_last + options_.dwell, q, rest, rest, tau, false, m_diagonal);
  }
  const double duration = t_prev_ - t_first_;
  if (!(duration > 0)) throw Error("drive checks: the cycle has no duration (one sample and no dwell)");
  if (pass_ == 1) {
    first_pass_count_ = counted;
    first_pass_t_last_ = t_last;
    finish_cycle();
    for (detail::SingleDriveAccumulator& d : d_) d.start_steady_cycle(duration);
    if (needs_heat_) {
      pass_ = 2;
      count_ = 0;
      return true;
    }
  }
  if (pass_ == 2)
    for (int j = 0; j < 3; ++j)
      d_[static_cast<std::size_t>(j)].finish_heat(
          model_.parameters().drives[static_cast<std::size_t>(j)].motor.ambient_temperature);
  count_ = counted;
  done_ = true;
  return false;
}

template <int N> void DriveCheckAccumulator<N>::finish_cycle() {
  for (detail::SingleDriveAccumulator& d : d_) d.finish_cycle(t_prev_ - t_first_);
}

template <int N> DriveCheckReport DriveCheckAccumulator<N>::report() const {
  if (!done_) throw Error("drive checks: report() before the last pass ended (next_pass() returned false)");
  DriveCheckReport r;
  r.samples = count_;
  r.duration = (first_pass_t_last_ - t_first_) + options_.dwell;
  for (int j = 0; j < 3; ++j) {
    const std::size_t jj = static_cast<std::size_t>(j);
    r.drives[jj] = d_[jj].report(model_.parameters().drives[jj], model_.parameters().limits[jj], j);
  }
  return r;
}

template <int N, typename Samples>
DriveCheckReport check_drives(const Model<double, N>& model, const Samples& samples, const DriveCheckOptions& options) {
  DriveCheckAccumulator<N> acc(model, options);
  do {
    for (const auto& s : samples) acc.add(s.t, s.q, s.qd, s.qdd);
  } while (acc.next_pass());
  return acc.report();
}

}  // namespace rpr
