// rpr simulate: forward simulation (rpr::Simulator, SUNDIALS CVODE by default) from t = 0 under zero, constant,
// tabulated (open-loop) or computed-torque motor torques (docs/tool.md, "rpr simulate").
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <rpr/rpr.hpp>
#include <rpr/simulation.hpp>
#include <type_traits>

#include "cli_common.hpp"
#include "spline.hpp"
#include "trajectory.hpp"

namespace rpr_tool {

namespace {

struct SimulateOptions {
  ModelChoice model;
  std::string q0, dq0, atol, torque, motor_csv, track, kp = "400,400,400", kd = "40,40,40", out;
  std::string controller_model, integrator = "cvode_bdf", friction = "smooth", end_stops = "stop";
  double duration = 0, rtol = 1e-8, dt_out = 0.01, control_rate = 0, restitution = 0;
  CLI::Option* restitution_option = nullptr;
  CLI::Option* duration_option = nullptr;
  CLI::Option* control_rate_option = nullptr;
  CLI::Option* kp_option = nullptr;
  CLI::Option* kd_option = nullptr;
};

/// Motor torques tabulated against time (a loads CSV): columns t, motor1, motor2, motor3, others ignored.
struct MotorTable {
  std::vector<double> t;
  std::array<std::vector<double>, 3> motor;
};

MotorTable read_motor_csv(const std::string& path) {
  auto check = [](const CsvTable& table) {
    for (const char* name : {"t", "motor1", "motor2", "motor3"})
      if (table.column(name) < 0)
        throw InputError(table.path + ":1: header: missing column " + name +
                         " (a motor-torque CSV has columns t,motor1,motor2,motor3, as rpr loads writes)");
  };
  const CsvTable table = read_csv(path, check);
  const std::size_t ct = static_cast<std::size_t>(table.column("t"));
  MotorTable m;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double t = table.rows[r][ct];
    if (r > 0 && !(t > m.t.back()))
      throw InputError(table.where(r) + ": column t: not increasing (" + format_g(t) + " after " +
                       format_g(m.t.back()) + ")");
    m.t.push_back(t);
    for (int j = 0; j < 3; ++j)
      m.motor[static_cast<std::size_t>(j)].push_back(
          table.rows[r][static_cast<std::size_t>(table.column("motor" + std::to_string(j + 1)))]);
  }
  return m;
}

/// The rows of rpr simulate's CSV, one sample at a time, each checked to be finite.
class SampleWriter {
 public:
  explicit SampleWriter(std::FILE* f)
      : csv_(f, {"t", "q1", "q2", "q3", "dq1", "dq2", "dq3", "motor1", "motor2", "motor3"}) {}
  void write(const rpr::Sample& s) {
    double row[10] = {s.t};
    for (int j = 0; j < 3; ++j) {
      row[1 + j] = s.q(j);
      row[4 + j] = s.qd(j);
      row[7 + j] = s.motor_torque(j);
    }
    for (int i = 1; i < 10; ++i)
      if (!std::isfinite(row[i]))
        throw InputError("rpr simulate: the sample at t = " + format_g(s.t) + " s: " + csv_.header()[i] +
                         " is not finite (" + format_g(row[i]) + ")");
    csv_.row(row);
    ++count_;
    last_t_ = s.t;
  }
  std::size_t count() const { return count_; }
  double last_t() const { return last_t_; }

 private:
  CsvWriter csv_;
  std::size_t count_ = 0;
  double last_t_ = 0;
};

/// Where a failed run keeps its samples: "sim.csv" -> "sim.partial.csv" (else the name + ".partial.csv").
std::string partial_path(const std::string& out) {
  const std::string ext = ".csv";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0)
    return out.substr(0, out.size() - ext.size()) + ".partial.csv";
  return out + ".partial.csv";
}

/// The samples of a run under sampled control (--control-rate): the controller sees the state at t_k = k / rate and
/// its motor torques are held until t_{k+1} (zero-order hold, rpr::Simulator's start() and step()); a row is written
/// every \p periods_per_row periods, at T, and at a stop.
/// \return the final state's sample.
template <class ModelT, class Control>
rpr::Sample run_sampled_control(rpr::Simulator<ModelT>& sim, const rpr::Vector3d& q0, const rpr::Vector3d& qd0,
                                double T, double rate, long periods_per_row, Control&& control, SampleWriter& writer) {
  sim.start(0.0, q0, qd0);
  const long periods = static_cast<long>(std::ceil(T * rate - 1e-9));
  rpr::Sample s{0.0, q0, qd0, control(0.0, q0, qd0)};
  writer.write(s);
  for (long k = 0; k < periods; ++k) {
    const double t_next = k + 1 == periods ? T : static_cast<double>(k + 1) / rate;
    const rpr::StepStatus status = sim.step(t_next - sim.time(), s.motor_torque);
    s.t = sim.time();
    s.q = sim.q();
    s.qd = sim.qd();
    s.motor_torque = control(s.t, s.q, s.qd);
    if (status == rpr::StepStatus::stopped || k + 1 == periods || (k + 1) % periods_per_row == 0) writer.write(s);
    if (status == rpr::StepStatus::stopped) break;
  }
  return s;
}

/// One line per end-stop hit: which joint, which stop, when, how fast; and where a run stopped at one.
void print_end_stop_events(const rpr::SimulationResult& result, const rpr::JointLimits& stops) {
  for (const rpr::LimitEvent& e : result.limit_events) {
    const rpr::JointLimit& l = stops[static_cast<std::size_t>(e.joint)];
    std::printf("end stop: joint %d hit its %s stop (q%d = %s) at t = %s s, at %s %s\n", e.joint + 1,
                e.upper ? "upper" : "lower", e.joint + 1, format_g(e.upper ? l.upper : l.lower).c_str(),
                format_g(e.t).c_str(), format_g(std::abs(e.qd(e.joint))).c_str(), e.joint == 1 ? "m/s" : "rad/s");
  }
  if (result.stopped_at_limit)
    std::printf("end stop: the run stopped at the hit (--end-stops stop), t = %s s\n", format_g(result.t).c_str());
}

rpr::Integrator integrator_of(const std::string& name) {
  if (name == "cvode_adams") return rpr::Integrator::cvode_adams;
  if (name == "rk4") return rpr::Integrator::rk4;
  if (name == "semi_implicit_euler") return rpr::Integrator::semi_implicit_euler;
  if (name == "dopri5") return rpr::Integrator::dopri5;
  if (name == "dop853") return rpr::Integrator::dop853;
  return rpr::Integrator::cvode_bdf;
}

/// --atol: one number for every component, or six (q1, q2, q3, dq1, dq2, dq3).
Eigen::Matrix<double, 6, 1> parse_atol(const std::string& text) {
  Eigen::Matrix<double, 6, 1> atol;
  if (text.find(',') == std::string::npos) {
    double a = 0;
    const std::string reason = parse_number(csv_text::trim(text), a);
    if (!reason.empty()) throw UsageError("--atol: " + reason);
    require_positive_option(a, "--atol");
    require_option_in(a, 0, kMaxListValue, "--atol");
    atol.setConstant(a);
    return atol;
  }
  std::size_t start = 0;
  std::vector<double> v;
  while (true) {
    const std::size_t comma = text.find(',', start);
    double a = 0;
    const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string reason = parse_number(csv_text::trim(field), a);
    if (!reason.empty()) throw UsageError("--atol: value " + std::to_string(v.size() + 1) + ": " + reason);
    require_positive_option(a, "--atol");
    require_option_in(a, 0, kMaxListValue, "--atol");
    v.push_back(a);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 6)
    throw UsageError("--atol: expected 1 number, or 6 (q1,q2,q3,dq1,dq2,dq3) (got " + std::to_string(v.size()) + ")");
  for (int i = 0; i < 6; ++i) atol(i) = v[static_cast<std::size_t>(i)];
  return atol;
}

/// The simulator's options from the command line (the end stops' positions come with the model).
rpr::SimulationOptions solver_options(const SimulateOptions& o) {
  rpr::SimulationOptions options;
  options.integrator = integrator_of(o.integrator);
  if (o.restitution_option->count() > 0 && o.end_stops != "bounce")
    throw UsageError("--restitution goes with --end-stops bounce");
  if (!(o.restitution >= 0 && o.restitution <= 1))
    throw UsageError("--restitution: must be a number in [0, 1] (got " + format_g(o.restitution) + ")");
  options.on_limit = o.end_stops == "bounce" ? rpr::LimitAction::bounce : rpr::LimitAction::stop;
  options.restitution = o.restitution;
  options.friction = o.friction == "exact" ? rpr::FrictionSign::exact : rpr::FrictionSign::smooth;
  options.rtol = o.rtol;
  if (!o.atol.empty()) options.atol = parse_atol(o.atol);
  return options;
}

/// --control-rate: the control periods per output row (0: no sampled control).
long control_periods_per_row(const SimulateOptions& o) {
  if (o.control_rate_option->count() == 0) return 0;
  if (o.track.empty()) throw UsageError("--control-rate goes with --track");
  require_positive_option(o.control_rate, "--control-rate");
  require_option_in(o.control_rate, 0, 1e7, "--control-rate");
  // Rows at control instants only: the state between two of them is not the controller's business.
  const double per_row = o.dt_out * o.control_rate;
  const long periods = std::lround(per_row);
  if (periods < 1 || std::abs(per_row - static_cast<double>(periods)) > 1e-9 * per_row)
    throw UsageError("--dt-out (" + format_g(o.dt_out) + " s) must be a whole number of control periods (1 / " +
                     format_g(o.control_rate) + " Hz)");
  return periods;
}

/// What the run is driven by, read from the files: the duration, the initial state, the motor-torque table or the
/// reference to track.
struct RunInputs {
  double T = 0;
  rpr::Vector3d x0 = rpr::Vector3d::Zero(), v0 = rpr::Vector3d::Zero();
  MotorTable table;  ///< --motor-csv
  bool from_table = false;
  std::unique_ptr<Reference> reference;  ///< --track
};

RunInputs read_run_inputs(const SimulateOptions& o, const std::optional<rpr::Vector3d>& q0,
                          const std::optional<rpr::Vector3d>& dq0) {
  RunInputs in;
  in.T = o.duration;
  in.x0 = q0.value_or(rpr::Vector3d::Zero());
  in.v0 = dq0.value_or(rpr::Vector3d::Zero());
  if (!o.motor_csv.empty()) {
    in.table = read_motor_csv(o.motor_csv);
    in.from_table = true;
    if (o.duration_option->count() == 0) in.T = in.table.t.back();
  }
  if (!o.track.empty()) {
    const Trajectory traj = read_trajectory_csv(o.track);
    in.reference = std::make_unique<Reference>(traj);
    if (o.duration_option->count() == 0) in.T = traj.t.back();
    rpr::Vector3d r, rd, rdd;
    (*in.reference)(0.0, r, rd, rdd);
    if (!q0) in.x0 = r;
    if (!dq0) in.v0 = rd;
  }
  if (!(in.T > 0)) throw InputError("the simulation would end at t = " + format_g(in.T) + ": give --duration > 0");
  require_row_count(in.T, o.dt_out, "--dt-out", "rows");
  return in;
}

/// The motor torques of the run: constant (--torque), from the table (--motor-csv), or the computed-torque controller
/// tracking the reference with its own model (the plant's, or --controller-model's).
template <class ModelT>
rpr::MotorTorqueFunction motor_function(const RunInputs& in, const ModelT& model,
                                        const std::optional<rpr::ModelDescription>& belief, const rpr::Vector3d& torque,
                                        const rpr::Vector3d& kp, const rpr::Vector3d& kd, rpr::FrictionSign friction) {
  if (in.from_table) {
    const MotorTable* table = &in.table;
    return [table](double t, const rpr::Vector3d&, const rpr::Vector3d&) {
      return rpr::Vector3d(interpolate_linear(table->t, table->motor[0], t),
                           interpolate_linear(table->t, table->motor[1], t),
                           interpolate_linear(table->t, table->motor[2], t));
    };
  }
  if (in.reference) {
    const Reference* ref = in.reference.get();
    const rpr::ComputedTorque<ModelT> controller(belief ? ModelT(belief->parameters) : model, kp, kd, friction);
    return [controller, ref](double t, const rpr::Vector3d& q, const rpr::Vector3d& qd) {
      rpr::Vector3d r, rd, rdd;
      (*ref)(t, r, rd, rdd);
      return controller.motor_torques(q, qd, r, rd, rdd);
    };
  }
  return rpr::constant_torque(torque);
}

/// Runs the simulator, the samples streamed to the file as they come (the memory does not grow with the duration);
/// the file is put in place when the run is complete, or kept as <out>.partial.csv when it fails.
template <class ModelT>
rpr::SimulationResult simulate_to_file(rpr::Simulator<ModelT>& sim, const SimulateOptions& o, const RunInputs& in,
                                       long periods_per_row, const rpr::MotorTorqueFunction& motor,
                                       std::size_t& rows) {
  AtomicOutput out(o.out);
  SampleWriter writer(out.file());
  sim.set_sample_callback([&writer](const rpr::Sample& s) { writer.write(s); });
  rpr::SimulationResult result;
  try {
    if (periods_per_row > 0) {
      const rpr::Sample last = run_sampled_control(sim, in.x0, in.v0, in.T, o.control_rate, periods_per_row, motor,
                                                   writer);
      result.t = last.t;
      result.q = last.q;
      result.limit_events = sim.limit_events();
      result.stopped_at_limit = last.t < in.T;  // only a stop ends the periods early
    } else {
      sim.run(0.0, in.T, in.x0, in.v0, o.dt_out, motor, result);
    }
  } catch (const rpr::SimulationError& e) {
    if (e.cause() == rpr::SimulationError::Cause::sample_callback_threw) std::rethrow_exception(e.callback_exception());
    if (writer.count() == 0) throw SimulationFailed("rpr simulate: " + std::string(e.what()) + " (no sample, no output)");
    const std::string partial = partial_path(o.out);
    out.keep_as(partial);
    const std::string kept = writer.count() == 1 ? "the sample at t = " + format_g(writer.last_t()) + " s is in "
                                                 : "the " + std::to_string(writer.count()) + " samples up to t = " +
                                                       format_g(writer.last_t()) + " s are in ";
    throw SimulationFailed("rpr simulate: " + std::string(e.what()) + "; " + kept + partial);
  }
  out.commit();
  rows = writer.count();
  return result;
}

int run(const SimulateOptions& o) {
  // The command line first (exit code 2), then the files (exit code 1).
  const int sources = !o.torque.empty() + !o.motor_csv.empty() + !o.track.empty();
  if (sources > 1) throw UsageError("give at most one of --torque, --motor-csv and --track");
  if (o.duration_option->count() > 0) require_duration_option(o.duration, "--duration");
  if (o.duration_option->count() == 0 && o.motor_csv.empty() && o.track.empty())
    throw UsageError("--duration is required (it defaults to the file's last time only with --motor-csv or --track)");
  require_positive_option(o.rtol, "--rtol");
  require_option_in(o.rtol, 1e-15, 1, "--rtol");
  require_positive_option(o.dt_out, "--dt-out");
  rpr::SimulationOptions options = solver_options(o);
  const std::optional<rpr::Vector3d> q0 =
      o.q0.empty() ? std::nullopt : std::optional<rpr::Vector3d>(parse_triplet(o.q0, "--q0"));
  const std::optional<rpr::Vector3d> dq0 =
      o.dq0.empty() ? std::nullopt : std::optional<rpr::Vector3d>(parse_triplet(o.dq0, "--dq0"));
  const rpr::Vector3d torque = o.torque.empty() ? rpr::Vector3d::Zero() : parse_triplet(o.torque, "--torque");
  const rpr::Vector3d kp = parse_triplet(o.kp, "--kp"), kd = parse_triplet(o.kd, "--kd");
  if (o.track.empty() && (o.kp_option->count() > 0 || o.kd_option->count() > 0))
    throw UsageError("--kp and --kd go with --track");
  if (o.track.empty() && !o.controller_model.empty()) throw UsageError("--controller-model goes with --track");
  const long periods_per_row = control_periods_per_row(o);
  if (!o.model.given()) throw UsageError("--model FILE or --scheme N is required");

  const rpr::ModelDescription m = o.model.load();
  // The model's position limits are the end stops (its velocity and acceleration limits are not); none: no stops.
  options.model_end_stops = o.end_stops != "none";
  std::optional<rpr::ModelDescription> belief;
  if (!o.controller_model.empty()) {
    belief = rpr::read_model_file(o.controller_model);
    if (belief->scheme != m.scheme)
      throw InputError(o.controller_model + ": scheme " + std::to_string(belief->scheme) +
                       ": the controller's model must be of the plant's scheme " + std::to_string(m.scheme));
  }
  const RunInputs in = read_run_inputs(o, q0, dq0);

  return rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
    using ModelT = std::decay_t<decltype(model)>;
    const rpr::MotorTorqueFunction motor = motor_function(in, model, belief, torque, kp, kd, options.friction);
    rpr::Simulator<ModelT> sim(model, options);
    std::size_t rows = 0;
    const rpr::SimulationResult result = simulate_to_file(sim, o, in, periods_per_row, motor, rows);
    std::printf("rpr simulate: scheme %d, t = 0 .. %s s, %zu rows -> %s; final q = (%.6g, %.6g, %.6g)\n", m.scheme,
                format_g(result.t).c_str(), rows, o.out.c_str(), result.q(0), result.q(1), result.q(2));
    print_end_stop_events(result, sim.end_stops());
    return 0;
  });
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Forward simulation from t = 0 (SUNDIALS CVODE BDF by default) under zero motor torque, constant torques "
      "(--torque), torques tabulated against time (--motor-csv, e.g. a loads CSV: open loop) or computed-torque "
      "control along a trajectory (--track)");
  opt->model.add_to(*cmd);
  cmd->add_option("--q0", opt->q0, "Initial joint positions q1,q2,q3 (default 0,0,0; with --track the reference's)");
  cmd->add_option("--dq0", opt->dq0, "Initial joint velocities (default 0,0,0; with --track the reference's)");
  opt->duration_option = cmd->add_option(
      "--duration", opt->duration, "End time T [s]; with --motor-csv or --track it defaults to the file's last t");
  cmd->add_option("--rtol", opt->rtol, "Relative tolerance (default 1e-8)");
  cmd->add_option("--atol", opt->atol,
                  "Absolute tolerance: one number for all, or q1,q2,q3,dq1,dq2,dq3 (default 1e-10)");
  cmd->add_option("--dt-out", opt->dt_out, "Output interval [s] (default 0.01); rows at t = 0, D, 2D, ... and T");
  cmd->add_option("--torque", opt->torque, "Constant motor torques M_D a,b,c [N m]");
  cmd->add_option("--motor-csv", opt->motor_csv,
                  "Open-loop motor torques from a CSV with columns t,motor1,motor2,motor3 (e.g. rpr loads --out), "
                  "interpolated linearly, held constant outside its time range");
  cmd->add_option("--track", opt->track,
                  "Follow this trajectory CSV by computed-torque control: M_D = motor_torques(inverse_dynamics(q, qd, "
                  "qdd_ref + Kp e + Kd de))");
  opt->kp_option = cmd->add_option("--kp", opt->kp, "Position gains of --track a,b,c [1/s^2] (default 400,400,400)");
  opt->kd_option = cmd->add_option("--kd", opt->kd, "Velocity gains of --track a,b,c [1/s] (default 40,40,40)");
  cmd->add_option("--controller-model", opt->controller_model,
                  "With --track: the model file the controller computes with (what it believes the arm to be, e.g. "
                  "a wrong payload); default the plant's own model");
  opt->control_rate_option =
      cmd->add_option("--control-rate", opt->control_rate,
                      "With --track: sampled control at this rate [Hz]: the state sampled at t_k = k / rate, the "
                      "torques held until the next sample (zero-order hold); --dt-out a whole number of periods. "
                      "Default: continuous control");
  cmd->add_option("--integrator", opt->integrator,
                  "cvode_bdf (default), cvode_adams, dopri5, dop853, rk4 or semi_implicit_euler")
      ->check(CLI::IsMember({"cvode_bdf", "cvode_adams", "dopri5", "dop853", "rk4", "semi_implicit_euler"}));
  cmd->add_option("--friction", opt->friction,
                  "Coulomb friction sign: smooth (default; the model's friction_regularisation) or exact")
      ->check(CLI::IsMember({"smooth", "exact"}));
  cmd->add_option("--end-stops", opt->end_stops,
                  "The model's position limits are end stops: stop (default: the run ends at the first hit), bounce "
                  "(an impact with --restitution, then on), or none (no end stops)")
      ->check(CLI::IsMember({"stop", "bounce", "none"}));
  opt->restitution_option = cmd->add_option(
      "--restitution", opt->restitution,
      "Coefficient of restitution of --end-stops bounce, in [0, 1] (default 0: the joint comes to rest on the stop)");
  cmd->add_option("--out", opt->out, "Output CSV: t,q1,q2,q3,dq1,dq2,dq3,motor1,motor2,motor3")->required();
  cmd->callback([&action, opt]() { action = [opt]() { return run(*opt); }; });
}

}  // namespace rpr_tool
