// Parameter identification with the base-parameter regressor (docs/identification.md).
//
// A "measurement" is simulated: the built-in example arm (rpr::example_parameters) follows an exciting trajectory, a
// sum of sines per joint; its joint torques come from rpr::inverse_dynamics and get Gaussian noise. The base
// parameters theta are then identified by weighted least squares on the stacked regressor Y, and compared with the
// true theta = rpr::base_parameters(model); the identified model predicts the torques of a second trajectory.
//
// usage: identify_parameters [scheme 1|2|3] [tilt of the base, degrees (0: vertical gravity)] [noise, fraction of
//        each joint's RMS torque]
#include <rpr/rpr.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

/// q(t) = q0 + sum_k a_k sin(w_k t + phi_k) per joint, with its derivatives.
struct Trajectory {
  static constexpr int kHarmonics = 5;
  rpr::Vector3d q0;
  double a[3][kHarmonics], w[kHarmonics], phi[3][kHarmonics];

  Trajectory(std::mt19937& rng, const rpr::Vector3d& amplitude) : q0(0.0, 0.0, 0.0) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < kHarmonics; ++k) w[k] = 2.0 * M_PI * 0.1 * (k + 1);  // 0.1 .. 0.5 Hz
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < kHarmonics; ++k) {
        a[j][k] = amplitude(j) * (0.3 + 0.7 * u(rng)) / kHarmonics;
        phi[j][k] = 2.0 * M_PI * u(rng);
      }
  }

  void at(double t, rpr::Vector3d& q, rpr::Vector3d& qd, rpr::Vector3d& qdd) const {
    q = q0;
    qd.setZero();
    qdd.setZero();
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < kHarmonics; ++k) {
        const double s = std::sin(w[k] * t + phi[j][k]), c = std::cos(w[k] * t + phi[j][k]);
        q(j) += a[j][k] * s;
        qd(j) += a[j][k] * w[k] * c;
        qdd(j) -= a[j][k] * w[k] * w[k] * s;
      }
  }
};

template <typename ModelT> int run(ModelT model, double tilt_deg, double noise) {
  constexpr int N = ModelT::scheme;
  constexpr int P = rpr::kBaseParameterCount<N>;
  const double tilt = tilt_deg * M_PI / 180.0;
  model.set_gravity(rpr::Vector3d(0.0, 9.81 * std::sin(tilt), -9.81 * std::cos(tilt)));  // base turned about x0
  std::printf("scheme %d, gravity (%.3f, %.3f, %.3f) m/s^2, noise %.1f %% of each joint's RMS torque\n", N,
              model.gravity()(0), model.gravity()(1), model.gravity()(2), 100.0 * noise);

  // Columns that this gravity can identify; the others are dropped (their theta stays unknown).
  const auto ok = rpr::identifiable_columns(model);
  std::vector<int> cols;
  for (int k = 0; k < P; ++k)
    if (ok[k]) cols.push_back(k);
  const int p = static_cast<int>(cols.size());
  if (p < P) std::printf("vertical gravity: %d base parameters are not identifiable and are dropped\n", P - p);

  // The measurement: 20 s at 100 Hz.
  std::mt19937 rng(2024);
  const Trajectory traj(rng, rpr::Vector3d(2.5, 0.3, 2.0));
  const int samples = 2000;
  const double dt = 0.01;
  Eigen::MatrixXd Y(3 * samples, p);
  Eigen::VectorXd tau(3 * samples);
  rpr::Vector3d q, qd, qdd;
  for (int i = 0; i < samples; ++i) {
    traj.at(i * dt, q, qd, qdd);
    const rpr::RegressorMatrix<double, N> Yi = rpr::regressor(model, q, qd, qdd);
    for (int c = 0; c < p; ++c) Y.block<3, 1>(3 * i, c) = Yi.col(cols[c]);
    tau.segment<3>(3 * i) = rpr::inverse_dynamics(model, q, qd, qdd);
  }
  // Noise of a given fraction of each joint's RMS torque; the rows are weighted by 1 / sigma_j.
  rpr::Vector3d rms = rpr::Vector3d::Zero();
  for (int i = 0; i < samples; ++i) rms += tau.segment<3>(3 * i).cwiseAbs2();
  rms = (rms / samples).cwiseSqrt();
  const rpr::Vector3d sigma = noise * rms;
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < samples; ++i)
    for (int j = 0; j < 3; ++j) {
      tau(3 * i + j) += sigma(j) * gauss(rng);
      const double wgt = 1.0 / sigma(j);
      tau(3 * i + j) *= wgt;
      Y.row(3 * i + j) *= wgt;
    }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Y);
  const Eigen::VectorXd estimate = qr.solve(tau);
  // Standard deviations from the covariance (Y^T Y)^-1 of the weighted problem (unit noise).
  const Eigen::MatrixXd cov = (Y.transpose() * Y).inverse();

  const rpr::BaseParameterVector<double, N> truth = rpr::base_parameters(model);
  std::printf("\n%-8s %-48s %14s %14s %10s %10s\n", "theta", "meaning", "true", "identified", "rel. err", "rel. std");
  for (int k = 0, c = 0; k < P; ++k) {
    const char* name = rpr::base_parameter_names<N>()[k];
    const char* meaning = rpr::base_parameter_meanings<N>()[k];
    if (!ok[k]) {
      std::printf("%-8s %-48s %14.6g %14s\n", name, meaning, truth(k), "(dropped)");
      continue;
    }
    const double err = std::abs(estimate(c) - truth(k)) / std::abs(truth(k));
    const double std_rel = std::sqrt(cov(c, c)) / std::abs(truth(k));
    std::printf("%-8s %-48s %14.6g %14.6g %10.2e %10.2e\n", name, meaning, truth(k), estimate(c), err, std_rel);
    ++c;
  }

  // Prediction on a second trajectory, without noise: theta drives the torques through Y.
  const Trajectory check(rng, rpr::Vector3d(2.0, 0.25, 2.5));
  rpr::BaseParameterVector<double, N> theta_hat = rpr::BaseParameterVector<double, N>::Zero();
  for (int c = 0; c < p; ++c) theta_hat(cols[c]) = estimate(c);
  rpr::Vector3d err2 = rpr::Vector3d::Zero(), ref2 = rpr::Vector3d::Zero();
  for (int i = 0; i < samples; ++i) {
    check.at(i * dt, q, qd, qdd);
    const rpr::Vector3d predicted = rpr::regressor(model, q, qd, qdd) * theta_hat;
    const rpr::Vector3d actual = rpr::inverse_dynamics(model, q, qd, qdd);
    err2 += (predicted - actual).cwiseAbs2();
    ref2 += actual.cwiseAbs2();
  }
  const rpr::Vector3d err_rms = (err2 / samples).cwiseSqrt(), ref_rms = (ref2 / samples).cwiseSqrt();
  std::printf("\ntorque prediction on a second trajectory, RMS error [N m, N, N m]: %.4g %.4g %.4g\n", err_rms(0),
              err_rms(1), err_rms(2));
  std::printf("relative to the RMS torque:                                     %.2e %.2e %.2e\n",
              err_rms(0) / ref_rms(0), err_rms(1) / ref_rms(1), err_rms(2) / ref_rms(2));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int scheme = argc > 1 ? std::atoi(argv[1]) : 1;
  const double tilt = argc > 2 ? std::atof(argv[2]) : 0.0;
  const double noise = argc > 3 ? std::atof(argv[3]) : 0.01;
  try {
    return rpr::with_model(scheme, rpr::example_parameters(scheme),
                           [&](const auto& model) { return run(model, tilt, noise); });
  } catch (const rpr::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
