/// \file loads.hpp
/// \brief Drive loads along a sampled motion (inverse dynamics, exact friction sign) and the figures for sizing drives.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "csv.hpp"
#include "model_json.hpp"
#include "rpr/rpr.hpp"
#include "trajectory.hpp"

namespace rpr_tool {

/// \brief Per sample: joint-side tau, motor torque M_D = tau / n, motor speed n qd [rad/s], power M_D n qd [W].
struct LoadsTable {
  std::vector<double> t;
  std::vector<rpr::Vector3d> tau, motor, speed, power;
};

/// \brief Inverse dynamics at every sample of \p traj, with the exact friction sign (sgn 0 = 0) by default, or the
/// smooth one of the simulation (v / sqrt(v^2 + v_eps^2), v_eps the model's friction_regularisation).
inline LoadsTable compute_loads(const ModelDescription& m, const Trajectory& traj,
                                rpr::FrictionSign friction = rpr::FrictionSign::exact) {
  LoadsTable out;
  out.t = traj.t;
  rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
    rpr::Vector3d n;
    for (int j = 0; j < 3; ++j) n(j) = model.parameters().drives[static_cast<std::size_t>(j)].gear_ratio;
    for (std::size_t k = 0; k < traj.size(); ++k) {
      const rpr::Vector3d tau = rpr::inverse_dynamics(model, traj.q[k], traj.qd[k], traj.qdd[k], friction);
      const rpr::Vector3d motor = rpr::motor_torques(model, tau);
      const rpr::Vector3d speed = n.cwiseProduct(traj.qd[k]);
      out.tau.push_back(tau);
      out.motor.push_back(motor);
      out.speed.push_back(speed);
      out.power.push_back(motor.cwiseProduct(speed));
    }
    return 0;
  });
  return out;
}

/// The columns rpr loads writes.
inline std::vector<std::string> loads_columns() {
  return {"t",      "tau1",   "tau2",   "tau3",   "motor1", "motor2", "motor3",
          "speed1", "speed2", "speed3", "power1", "power2", "power3"};
}

inline void write_loads_csv(std::FILE* f, const LoadsTable& loads) {
  CsvWriter w(f, loads_columns());
  for (std::size_t k = 0; k < loads.t.size(); ++k) {
    std::vector<double> row{loads.t[k]};
    for (const auto* v : {&loads.tau[k], &loads.motor[k], &loads.speed[k], &loads.power[k]})
      for (int j = 0; j < 3; ++j) row.push_back((*v)(j));
    w.row(row);
  }
}

/// \brief What sizing a drive needs, per drive.
struct DriveSummary {
  rpr::Vector3d peak_torque, peak_torque_t;  ///< max |M_D| and the first time it occurs
  rpr::Vector3d rms_torque;                  ///< sqrt( integral of M_D^2 dt / duration ), trapezoidal rule
  rpr::Vector3d peak_speed;                  ///< max |n qd| [rad/s]
  rpr::Vector3d peak_power, peak_power_t;    ///< max |M_D n qd| [W] and the first time it occurs
};

/// \brief RMS over time of samples \p y at times \p t: sqrt( trapz(t, y^2) / (t_last - t_first) ), the trapezoidal
/// rule applied to y^2 (so a constant gives itself, and uneven sampling is weighted by time, not by count).
inline double rms_trapezoidal(const std::vector<double>& t, const std::vector<double>& y) {
  if (t.size() < 2) return y.empty() ? 0.0 : std::abs(y.front());
  double integral = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k)
    integral += 0.5 * (t[k + 1] - t[k]) * (y[k] * y[k] + y[k + 1] * y[k + 1]);
  return std::sqrt(integral / (t.back() - t.front()));
}

inline DriveSummary summarize(const LoadsTable& loads) {
  DriveSummary s;
  s.peak_torque.setZero();
  s.peak_torque_t.setConstant(loads.t.front());
  s.peak_speed.setZero();
  s.peak_power.setZero();
  s.peak_power_t.setConstant(loads.t.front());
  for (int j = 0; j < 3; ++j) {
    std::vector<double> m(loads.t.size());
    for (std::size_t k = 0; k < loads.t.size(); ++k) {
      m[k] = loads.motor[k](j);
      if (std::abs(m[k]) > s.peak_torque(j)) {
        s.peak_torque(j) = std::abs(m[k]);
        s.peak_torque_t(j) = loads.t[k];
      }
      s.peak_speed(j) = std::max(s.peak_speed(j), std::abs(loads.speed[k](j)));
      if (std::abs(loads.power[k](j)) > s.peak_power(j)) {
        s.peak_power(j) = std::abs(loads.power[k](j));
        s.peak_power_t(j) = loads.t[k];
      }
    }
    s.rms_torque(j) = rms_trapezoidal(loads.t, m);
  }
  return s;
}

}  // namespace rpr_tool
