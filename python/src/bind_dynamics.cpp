// The dynamics: inverse and forward dynamics (batches by the library's batch functions), M, C, G, F, motor torques,
// energies, derivatives and the regressor, for one state or a batch.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "py_arrays.hpp"
#include "py_model.hpp"

namespace rpr_py {

namespace {

using namespace nb::literals;

/// States per block of the batch path: 9 input and 3 output arrays of this many doubles stay in the L1 cache.
constexpr std::size_t kBlock = 256;

/// Inverse or forward dynamics of many states through the library's batch functions (rpr::inverse_dynamics_batch,
/// rpr::forward_dynamics_batch), which read structure of arrays: the states are copied into blocks of kBlock states
/// per joint, \p batch(k, in, out) evaluates a block of k states, and the results are copied back in C order. Without
/// the GIL; the threads split the states as the batch functions split theirs.
template <typename Batch>
void in_blocks(const States& states, unsigned threads, const VectorArray* const (&args)[3], double* out,
               const Batch& batch) {
  nb::gil_scoped_release release;
  rpr::detail::run_chunks(states.size, threads, [&](std::size_t begin, std::size_t end) {
    double in[3][3][kBlock], result[3][kBlock];
    for (std::size_t i0 = begin; i0 < end; i0 += kBlock) {
      const std::size_t k = std::min(kBlock, end - i0);
      for (int a = 0; a < 3; ++a) {
        const VectorArray& v = *args[a];
        if (v.state_stride == 3 && v.entry_stride == 1) {  // C order, the common case: a plain transpose
          const double* p = v.data + 3 * i0;
          for (std::size_t s = 0; s < k; ++s)
            for (int j = 0; j < 3; ++j) in[a][j][s] = p[3 * s + j];
        } else {
          for (std::size_t s = 0; s < k; ++s)
            for (int j = 0; j < 3; ++j) in[a][j][s] = v.at(i0 + s, j);
        }
      }
      batch(k, in, result);
      double* o = out + 3 * i0;
      for (std::size_t s = 0; s < k; ++s)
        for (int j = 0; j < 3; ++j) o[3 * s + j] = result[j][s];
    }
  });
}

using Block = double[3][3][kBlock];
using BlockResult = double[3][kBlock];

Array inverse_dynamics(const PyModel& model, const ArrayLike& q_arg, const ArrayLike& qd_arg, const ArrayLike& qdd_arg,
                       const std::string& friction, int threads) {
  VectorArray q = vector_array(q_arg, "q"), qd = vector_array(qd_arg, "qd"), qdd = vector_array(qdd_arg, "qdd");
  const States s = join_states({{"q", &q}, {"qd", &qd}, {"qdd", &qdd}});
  const rpr::FrictionSign mode = friction_sign(friction);
  if (!s.batch)
    return evaluate(model, s, {3}, threads, [&](const auto& m, std::size_t, double* out) {
      store(rpr::inverse_dynamics(m, q.vector3(0), qd.vector3(0), qdd.vector3(0), mode), out);
    });
  const unsigned n_threads = thread_count(threads);
  Output out = new_output(s, {3});
  model.visit([&](const auto& m) {
    in_blocks(s, n_threads, {&q, &qd, &qdd}, out.data, [&](std::size_t k, const Block& in, BlockResult& result) {
      rpr::StateBatch b;
      b.size = k;
      b.q = {in[0][0], in[0][1], in[0][2]};
      b.qd = {in[1][0], in[1][1], in[1][2]};
      b.qdd = {in[2][0], in[2][1], in[2][2]};
      rpr::inverse_dynamics_batch(m, b, rpr::TorqueBatch{{result[0], result[1], result[2]}}, {mode, 1});
    });
  });
  return out.array;
}

Array forward_dynamics(const PyModel& model, const ArrayLike& q_arg, const ArrayLike& qd_arg, const ArrayLike& tau_arg,
                       const std::string& friction, int threads) {
  VectorArray q = vector_array(q_arg, "q"), qd = vector_array(qd_arg, "qd"), tau = vector_array(tau_arg, "tau");
  const States s = join_states({{"q", &q}, {"qd", &qd}, {"tau", &tau}});
  const rpr::FrictionSign mode = friction_sign(friction);
  if (!s.batch)
    return evaluate(model, s, {3}, threads, [&](const auto& m, std::size_t, double* out) {
      store(rpr::forward_dynamics(m, q.vector3(0), qd.vector3(0), tau.vector3(0), mode), out);
    });
  const unsigned n_threads = thread_count(threads);
  Output out = new_output(s, {3});
  model.visit([&](const auto& m) {
    in_blocks(s, n_threads, {&q, &qd, &tau}, out.data, [&](std::size_t k, const Block& in, BlockResult& result) {
      rpr::ForceBatch b;
      b.size = k;
      b.q = {in[0][0], in[0][1], in[0][2]};
      b.qd = {in[1][0], in[1][1], in[1][2]};
      b.tau = {in[2][0], in[2][1], in[2][2]};
      rpr::forward_dynamics_batch(m, b, rpr::AccelerationBatch{{result[0], result[1], result[2]}}, {mode, 1});
    });
  });
  return out.array;
}

/// A function of q alone, as a (dims...) result per state.
template <typename F>
Array of_q(const PyModel& model, const ArrayLike& q_arg, std::initializer_list<std::size_t> dims, int threads,
           const F& f) {
  VectorArray q = vector_array(q_arg, "q");
  const States s = join_states({{"q", &q}});
  return evaluate(model, s, dims, threads,
                  [&](const auto& m, std::size_t i, double* out) { store(f(m, q.vector3(i)), out); });
}

/// A function of (q, qd) (the second argument named \p second), as a (dims...) result per state.
template <typename F>
Array of_q_qd(const PyModel& model, const ArrayLike& q_arg, const ArrayLike& qd_arg, const char* second,
              std::initializer_list<std::size_t> dims, int threads, const F& f) {
  VectorArray q = vector_array(q_arg, "q"), qd = vector_array(qd_arg, second);
  const States s = join_states({{"q", &q}, {second, &qd}});
  return evaluate(model, s, dims, threads,
                  [&](const auto& m, std::size_t i, double* out) { store(f(m, q.vector3(i), qd.vector3(i)), out); });
}

/// A function of one 3-vector per state that is not q (qd, tau, motor torques), named \p name.
template <typename F>
Array of_vector(const PyModel& model, const ArrayLike& arg, const char* name, int threads, const F& f) {
  VectorArray v = vector_array(arg, name);
  const States s = join_states({{name, &v}});
  return evaluate(model, s, {3}, threads,
                  [&](const auto& m, std::size_t i, double* out) { store(f(m, v.vector3(i)), out); });
}

/// The three 3x3 matrices of rpr::DynamicsDerivatives for every state, as a tuple of arrays.
template <typename F>
nb::typed<nb::tuple, Array, Array, Array> derivatives(const PyModel& model, const ArrayLike& q_arg,
                                                      const ArrayLike& qd_arg, const ArrayLike& x_arg,
                                                      const char* third, int threads, const F& f) {
  VectorArray q = vector_array(q_arg, "q"), qd = vector_array(qd_arg, "qd"), x = vector_array(x_arg, third);
  const States s = join_states({{"q", &q}, {"qd", &qd}, {third, &x}});
  const unsigned n_threads = thread_count(threads);
  Output d_dq = new_output(s, {3, 3}), d_dqd = new_output(s, {3, 3}), d_dx = new_output(s, {3, 3});
  model.visit([&](const auto& m) {
    for_each_state(s.size, n_threads, [&](std::size_t i) {
      const rpr::DynamicsDerivatives<double> d = f(m, q.vector3(i), qd.vector3(i), x.vector3(i));
      store(d.d_dq, d_dq.data + 9 * i);
      store(d.d_dqd, d_dqd.data + 9 * i);
      store(d.d_dthird, d_dx.data + 9 * i);
    });
  });
  return nb::typed<nb::tuple, Array, Array, Array>(nb::make_tuple(d_dq.array, d_dqd.array, d_dx.array));
}

template <typename M> constexpr std::size_t base_parameter_count(const M&) {
  return static_cast<std::size_t>(rpr::kBaseParameterCount<M::scheme>);
}

template <typename Names> std::vector<std::string> string_list(const Names& names) {
  return std::vector<std::string>(names.begin(), names.end());
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using SoA = nb::ndarray<const double, nb::shape<3, -1>, nb::c_contig, nb::device::cpu>;

/// The C++ side of bench/python_batch_bench.py: rpr::inverse_dynamics_batch on states given as structure of arrays,
/// as a C++ caller gives them, \p repeats times; per repeat the thread's CPU time and the wall time [s].
std::vector<std::pair<double, double>> time_inverse_dynamics_batch(const PyModel& model, const SoA& q, const SoA& qd,
                                                                   const SoA& qdd, int repeats,
                                                                   const std::string& friction) {
  const std::size_t n = q.shape(1);
  if (qd.shape(1) != n || qdd.shape(1) != n) throw rpr::ParameterError("qd", "q, qd, qdd must have one size");
  const rpr::FrictionSign mode = friction_sign(friction);
  std::vector<double> tau(3 * n);
  std::vector<std::pair<double, double>> times;
  nb::gil_scoped_release release;
  model.visit([&](const auto& m) {
    rpr::StateBatch b;
    b.size = n;
    for (int j = 0; j < 3; ++j) {
      b.q[j] = q.data() + j * n;
      b.qd[j] = qd.data() + j * n;
      b.qdd[j] = qdd.data() + j * n;
    }
    const rpr::TorqueBatch out{{tau.data(), tau.data() + n, tau.data() + 2 * n}};
    for (int r = 0; r < repeats; ++r) {
      const double cpu0 = thread_cpu_seconds();
      const auto wall0 = std::chrono::steady_clock::now();
      rpr::inverse_dynamics_batch(m, b, out, {mode, 1});
      const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall0;
      times.emplace_back(thread_cpu_seconds() - cpu0, wall.count());
    }
  });
  return times;
}

// The argument descriptions the docstrings share.
#define RPR_PY_ARGS_MODEL "    model: the manipulator (rpr.Model).\n"
#define RPR_PY_ARGS_Q "    q: joint positions (q1 [rad], q2 [m], q3 [rad]), shape (3,) or (N, 3).\n"
#define RPR_PY_ARGS_QD "    qd: joint velocities, shape (3,) or (N, 3).\n"
#define RPR_PY_ARGS_QDD "    qdd: joint accelerations, shape (3,) or (N, 3).\n"
#define RPR_PY_ARGS_TAU                                                                                               \
  "    tau: joint-side generalized forces (torques for joints 1, 3 [N m], force for joint 2 [N]), shape (3,) or (N, " \
  "3).\n"
#define RPR_PY_ARGS_FRICTION \
  "    friction: the sign of Coulomb friction: \"exact\" (sgn 0 = 0) or \"smooth\" (v / sqrt(v^2 + v_eps^2)).\n"
#define RPR_PY_ARGS_THREADS "    threads: threads for a batch (0: one per core).\n"
#define RPR_PY_BATCH \
  "\nA (3,) argument next to (N, 3) ones stands for all N states. Results are float64, shape (N, ...) for a batch.\n"

}  // namespace

void bind_dynamics(nb::module_& m) {
  m.def(
      "inverse_dynamics", &inverse_dynamics, "model"_a, "q"_a, "qd"_a, "qdd"_a, "friction"_a = "exact", "threads"_a = 1,
      "Joint-side generalized forces for a motion (torques for joints 1 and 3 [N m], force for joint 2 [N]):\n\n"
      "    tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)\n\n"
      "with M including the reflected rotor inertias I_rho n^2 (rpr::inverse_dynamics). A batch runs the "
      "vectorised batch code (rpr::inverse_dynamics_batch), equal to the single-state results to rounding.\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_QDD RPR_PY_ARGS_FRICTION RPR_PY_ARGS_THREADS
      "\nReturns:\n    tau, shape (3,) or (N, 3).\n" RPR_PY_BATCH);
  m.def(
      "forward_dynamics", &forward_dynamics, "model"_a, "q"_a, "qd"_a, "tau"_a, "friction"_a = "exact", "threads"_a = 1,
      "Joint accelerations produced by joint-side generalized forces, by a closed-form 3x3 solve:\n\n"
      "    qdd = M(q)^-1 (tau - C(q, qd) qd - G(q) - F(qd))\n\n"
      "(rpr::forward_dynamics; a batch runs rpr::forward_dynamics_batch).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_TAU RPR_PY_ARGS_FRICTION RPR_PY_ARGS_THREADS
      "\nReturns:\n    qdd, shape (3,) or (N, 3).\n" RPR_PY_BATCH);
  m.def(
      "mass_matrix",
      [](const PyModel& model, const ArrayLike& q, int threads) {
        return of_q(model, q, {3, 3}, threads,
                    [](const auto& mdl, const rpr::Vector3d& x) { return rpr::mass_matrix(mdl, x); });
      },
      "model"_a, "q"_a, "threads"_a = 1,
      "The joint-space mass matrix, the Hessian of the kinetic energy in qd, with the reflected rotor inertias:\n\n"
      "    M(q) = sum_i (m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i) + diag(I_rho_j n_j^2)\n\n"
      "(rpr::mass_matrix). Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_THREADS
      "\nReturns:\n    M, shape (3, 3) or (N, 3, 3), symmetric positive definite.\n");
  m.def(
      "inverse_mass_matrix",
      [](const PyModel& model, const ArrayLike& q, int threads) {
        return of_q(model, q, {3, 3}, threads,
                    [](const auto& mdl, const rpr::Vector3d& x) { return rpr::inverse_mass_matrix(mdl, x); });
      },
      "model"_a, "q"_a, "threads"_a = 1,
      "M(q)^-1 = adj M(q) / det M(q), in closed form with the scheme's zero pattern (rpr::inverse_mass_matrix).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_THREADS "\nReturns:\n    shape (3, 3) or (N, 3, 3).\n");
  m.def(
      "coriolis_matrix",
      [](const PyModel& model, const ArrayLike& q, const ArrayLike& qd, int threads) {
        return of_q_qd(model, q, qd, "qd", {3, 3}, threads,
                       [](const auto& mdl, const rpr::Vector3d& x, const rpr::Vector3d& v) {
                         return rpr::coriolis_matrix(mdl, x, v);
                       });
      },
      "model"_a, "q"_a, "qd"_a, "threads"_a = 1,
      "The Coriolis matrix in Christoffel form, so that dM/dt - 2 C is skew-symmetric:\n\n"
      "    C_kj = sum_i Gamma_kij qd_i,  Gamma_kij = (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) / 2\n\n"
      "(rpr::coriolis_matrix). Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_THREADS
      "\nReturns:\n    C, shape (3, 3) or (N, 3, 3).\n");
  m.def(
      "coriolis_vector",
      [](const PyModel& model, const ArrayLike& q, const ArrayLike& qd, int threads) {
        return of_q_qd(model, q, qd, "qd", {3}, threads,
                       [](const auto& mdl, const rpr::Vector3d& x, const rpr::Vector3d& v) {
                         return rpr::coriolis_vector(mdl, x, v);
                       });
      },
      "model"_a, "q"_a, "qd"_a, "threads"_a = 1,
      "The Coriolis and centrifugal generalized forces C(q, qd) qd = dM/dt qd - d/dq (qd^T M qd) / 2 "
      "(rpr::coriolis_vector).\n\nArgs:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_THREADS
      "\nReturns:\n    shape (3,) or (N, 3).\n");
  m.def(
      "gravity_torque",
      [](const PyModel& model, const ArrayLike& q, int threads) {
        return of_q(model, q, {3}, threads,
                    [](const auto& mdl, const rpr::Vector3d& x) { return rpr::gravity_torque(mdl, x); });
      },
      "model"_a, "q"_a, "threads"_a = 1,
      "The gravity and load vector, the generalized forces of the weights of the links and the payload:\n\n"
      "    G(q) = dV/dq,  V(q) = -sum_b m_b g0 . r_c,b(q)\n\n"
      "for the model's gravity vector g0, any direction (rpr::gravity_torque).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_THREADS "\nReturns:\n    G, shape (3,) or (N, 3).\n");
  m.def(
      "friction_torque",
      [](const PyModel& model, const ArrayLike& qd, const std::string& friction, int threads) {
        const rpr::FrictionSign mode = friction_sign(friction);
        return of_vector(model, qd, "qd", threads, [mode](const auto& mdl, const rpr::Vector3d& v) {
          return rpr::friction_torque(mdl, v, mode);
        });
      },
      "model"_a, "qd"_a, "friction"_a = "exact", "threads"_a = 1,
      "Motor-side viscous and Coulomb friction seen at the joints:\n\n"
      "    F_j(qd) = n_j^2 b_j qd_j + |n_j| tau_c_j sgn(qd_j)\n\n"
      "(rpr::friction_torque). Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_QD RPR_PY_ARGS_FRICTION RPR_PY_ARGS_THREADS
      "\nReturns:\n    F, shape (3,) or (N, 3).\n");
  m.def(
      "motor_torques",
      [](const PyModel& model, const ArrayLike& tau, int threads) {
        return of_vector(model, tau, "tau", threads,
                         [](const auto& mdl, const rpr::Vector3d& t) { return rpr::motor_torques(mdl, t); });
      },
      "model"_a, "tau"_a, "threads"_a = 1,
      "Motor torques from joint-side generalized forces, M_jD = tau_j / n_j (rpr::motor_torques).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_TAU RPR_PY_ARGS_THREADS
      "\nReturns:\n    the motor torques [N m], shape (3,) or (N, 3).\n");
  m.def(
      "joint_torques",
      [](const PyModel& model, const ArrayLike& motor, int threads) {
        return of_vector(model, motor, "motor", threads,
                         [](const auto& mdl, const rpr::Vector3d& t) { return rpr::joint_torques(mdl, t); });
      },
      "model"_a, "motor"_a, "threads"_a = 1,
      "Joint-side generalized forces from motor torques, tau_j = n_j M_jD (rpr::joint_torques).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL "    motor: motor torques M_D [N m], shape (3,) or (N, 3).\n" RPR_PY_ARGS_THREADS
      "\nReturns:\n    tau, shape (3,) or (N, 3).\n");
  m.def(
      "kinetic_energy",
      [](const PyModel& model, const ArrayLike& q_arg, const ArrayLike& qd_arg, int threads) {
        VectorArray q = vector_array(q_arg, "q"), qd = vector_array(qd_arg, "qd");
        const States s = join_states({{"q", &q}, {"qd", &qd}});
        return scalar_or_array(evaluate(model, s, {}, threads,
                                        [&](const auto& mdl, std::size_t i, double* out) {
                                          *out = rpr::kinetic_energy(mdl, q.vector3(i), qd.vector3(i));
                                        }),
                               s);
      },
      "model"_a, "q"_a, "qd"_a, "threads"_a = 1,
      "Kinetic energy of the links, the payload and the rotors, T = qd^T M(q) qd / 2 [J] (rpr::kinetic_energy).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_THREADS
      "\nReturns:\n    a float for one state, shape (N,) for a batch.\n");
  m.def(
      "potential_energy",
      [](const PyModel& model, const ArrayLike& q_arg, int threads) {
        VectorArray q = vector_array(q_arg, "q");
        const States s = join_states({{"q", &q}});
        return scalar_or_array(evaluate(model, s, {}, threads,
                                        [&](const auto& mdl, std::size_t i, double* out) {
                                          *out = rpr::potential_energy(mdl, q.vector3(i));
                                        }),
                               s);
      },
      "model"_a, "q"_a, "threads"_a = 1,
      "Potential energy of the links and the payload in the gravity field, zero at the base origin:\n\n"
      "    V = -sum_b m_b g0 . r_c,b(q)  [J]\n\n"
      "(rpr::potential_energy). Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_THREADS
      "\nReturns:\n    a float for one state, shape (N,) for a batch.\n");
  m.def(
      "mass_matrix_partials",
      [](const PyModel& model, const ArrayLike& q_arg, int threads) {
        VectorArray q = vector_array(q_arg, "q");
        const States s = join_states({{"q", &q}});
        const unsigned n_threads = thread_count(threads);
        Output dq2 = new_output(s, {3, 3}), dq3 = new_output(s, {3, 3});
        model.visit([&](const auto& mdl) {
          for_each_state(s.size, n_threads, [&](std::size_t i) {
            const rpr::MassMatrixPartials<double> p = rpr::mass_matrix_partials(mdl, q.vector3(i));
            store(p.dq2, dq2.data + 9 * i);
            store(p.dq3, dq3.data + 9 * i);
          });
        });
        return nb::typed<nb::tuple, Array, Array>(nb::make_tuple(dq2.array, dq3.array));
      },
      "model"_a, "q"_a, "threads"_a = 1,
      "The partial derivatives dM/dq2 and dM/dq3 of the mass matrix (dM/dq1 = 0; dM/dq2 is zero but in scheme 3) "
      "(rpr::mass_matrix_partials).\n\nArgs:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_THREADS
      "\nReturns:\n    (dM/dq2, dM/dq3), each shape (3, 3) or (N, 3, 3).\n");
  m.def(
      "gravity_torque_jacobian",
      [](const PyModel& model, const ArrayLike& q, int threads) {
        return of_q(model, q, {3, 3}, threads,
                    [](const auto& mdl, const rpr::Vector3d& x) { return rpr::gravity_torque_jacobian(mdl, x); });
      },
      "model"_a, "q"_a, "threads"_a = 1,
      "The Jacobian of the gravity vector, dG/dq = d^2 V/dq^2, the Hessian of the potential energy (symmetric) "
      "(rpr::gravity_torque_jacobian).\n\nArgs:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_THREADS
      "\nReturns:\n    shape (3, 3) or (N, 3, 3).\n");
  m.def(
      "inverse_dynamics_derivatives",
      [](const PyModel& model, const ArrayLike& q, const ArrayLike& qd, const ArrayLike& qdd,
         const std::string& friction, int threads) {
        const rpr::FrictionSign mode = friction_sign(friction);
        return derivatives(
            model, q, qd, qdd, "qdd", threads,
            [mode](const auto& mdl, const rpr::Vector3d& x, const rpr::Vector3d& v, const rpr::Vector3d& a) {
              return rpr::inverse_dynamics_derivatives(mdl, x, v, a, mode);
            });
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, "friction"_a = "exact", "threads"_a = 1,
      "Partial derivatives of inverse dynamics in closed form (rpr::inverse_dynamics_derivatives):\n\n"
      "    dtau/dq = dM/dq qdd + dc/dq + dG/dq,  dtau/dqd = 2 C(q, qd) + dF/dqd,  dtau/dqdd = M(q)\n\n"
      "with c = C(q, qd) qd; the derivative of the exact friction sign is taken as 0.\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_QDD RPR_PY_ARGS_FRICTION RPR_PY_ARGS_THREADS
      "\nReturns:\n    (dtau/dq, dtau/dqd, dtau/dqdd), each shape (3, 3) or (N, 3, 3); "
      "entry [r, c] is d tau_r / d x_c.\n");
  m.def(
      "forward_dynamics_derivatives",
      [](const PyModel& model, const ArrayLike& q, const ArrayLike& qd, const ArrayLike& tau,
         const std::string& friction, int threads) {
        const rpr::FrictionSign mode = friction_sign(friction);
        return derivatives(
            model, q, qd, tau, "tau", threads,
            [mode](const auto& mdl, const rpr::Vector3d& x, const rpr::Vector3d& v, const rpr::Vector3d& t) {
              return rpr::forward_dynamics_derivatives(mdl, x, v, t, mode);
            });
      },
      "model"_a, "q"_a, "qd"_a, "tau"_a, "friction"_a = "exact", "threads"_a = 1,
      "Partial derivatives of forward dynamics in closed form (rpr::forward_dynamics_derivatives): at "
      "qdd = M^-1 (tau - h),\n\n"
      "    dqdd/dq = -M^-1 dtau_ID/dq,  dqdd/dqd = -M^-1 dtau_ID/dqd,  dqdd/dtau = M^-1\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_TAU RPR_PY_ARGS_FRICTION RPR_PY_ARGS_THREADS
      "\nReturns:\n    (dqdd/dq, dqdd/dqd, dqdd/dtau), each shape (3, 3) or (N, 3, 3).\n");
  m.def(
      "regressor",
      [](const PyModel& model, const ArrayLike& q_arg, const ArrayLike& qd_arg, const ArrayLike& qdd_arg,
         const std::string& friction, int threads) {
        VectorArray q = vector_array(q_arg, "q"), qd = vector_array(qd_arg, "qd"), qdd = vector_array(qdd_arg, "qdd");
        const States s = join_states({{"q", &q}, {"qd", &qd}, {"qdd", &qdd}});
        const rpr::FrictionSign mode = friction_sign(friction);
        const std::size_t p = model.visit([](const auto& mdl) { return base_parameter_count(mdl); });
        return evaluate(model, s, {3, p}, threads, [&](const auto& mdl, std::size_t i, double* out) {
          store(rpr::regressor(mdl, q.vector3(i), qd.vector3(i), qdd.vector3(i), mode), out);
        });
      },
      "model"_a, "q"_a, "qd"_a, "qdd"_a, "friction"_a = "exact", "threads"_a = 1,
      "The regressor of inverse dynamics in the base parameters (rpr::regressor, docs/identification.md):\n\n"
      "    tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd) = Y(q, qd, qdd) theta,  theta = base_parameters(model)\n\n"
      "Y depends on the model's lengths and gravity only.\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL RPR_PY_ARGS_Q RPR_PY_ARGS_QD RPR_PY_ARGS_QDD RPR_PY_ARGS_FRICTION RPR_PY_ARGS_THREADS
      "\nReturns:\n    Y, shape (3, P) or (N, 3, P), P = 18, 15, 20 for schemes 1, 2, 3.\n");
  m.def(
      "base_parameters",
      [](const PyModel& model) {
        const std::size_t p = model.visit([](const auto& mdl) { return base_parameter_count(mdl); });
        return evaluate(model, States{}, {p}, 1,
                        [](const auto& mdl, std::size_t, double* out) { store(rpr::base_parameters(mdl), out); });
      },
      "model"_a,
      "The base parameters theta of the model: the identifiable combinations of its link, payload and drive "
      "parameters, with inverse_dynamics(model, q, qd, qdd) = regressor(model, q, qd, qdd) @ theta "
      "(rpr::base_parameters; their names and meanings: base_parameter_names, base_parameter_meanings).");
  m.def(
      "base_parameter_names",
      [](const PyModel& model) {
        return model.visit([](const auto& mdl) {
          return string_list(rpr::base_parameter_names<std::decay_t<decltype(mdl)>::scheme>());
        });
      },
      "model"_a, "The names of the base parameters of the model's scheme (entry k names theta[k]).");
  m.def(
      "base_parameter_meanings",
      [](const PyModel& model) {
        return model.visit([](const auto& mdl) {
          return string_list(rpr::base_parameter_meanings<std::decay_t<decltype(mdl)>::scheme>());
        });
      },
      "model"_a, "The meanings of the base parameters, as combinations of the physical parameters.");
  m.def(
      "identifiable_columns",
      [](const PyModel& model, double tolerance) {
        return model.visit([&](const auto& mdl) {
          const auto flags = rpr::identifiable_columns(mdl, tolerance);
          return std::vector<bool>(flags.begin(), flags.end());
        });
      },
      "model"_a, "tolerance"_a = 1e-9,
      "Which base parameters the joint torques can determine under the model's gravity (rpr::identifiable_columns): "
      "entry k is False when column k of the regressor vanishes for this gravity direction (e.g. the horizontal "
      "first moments under vertical gravity).\n\n"
      "Args:\n" RPR_PY_ARGS_MODEL
      "    tolerance: a gravity component counts as zero if its size is at most tolerance * |g0|.\n");
  m.def("_time_inverse_dynamics_batch", &time_inverse_dynamics_batch, "model"_a, "q"_a, "qd"_a, "qdd"_a,
        "repeats"_a = 10, "friction"_a = "exact",
        "rpr::inverse_dynamics_batch timed in C++ on states as structure of arrays (q, qd, qdd of shape (3, N), C "
        "order), one thread: for each of the repeats the thread's CPU time and the wall time [s]. For "
        "bench/python_batch_bench.py.");
}

}  // namespace rpr_py
