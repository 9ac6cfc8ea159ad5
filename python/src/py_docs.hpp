// The pieces of docstrings the bindings share: the arguments every function of the states describes alike.
#pragma once

#define RPR_PY_ARGS_MODEL "    model: the manipulator (rpr.Model).\n"
#define RPR_PY_ARGS_Q "    q: joint positions (q1 [rad], q2 [m], q3 [rad]), shape (3,) or (N, 3).\n"
#define RPR_PY_ARGS_QD "    qd: joint velocities, shape (3,) or (N, 3).\n"
#define RPR_PY_ARGS_QDD "    qdd: joint accelerations, shape (3,) or (N, 3).\n"
#define RPR_PY_ARGS_TAU                                                                                        \
  "    tau: joint-side generalized forces (torques for joints 1, 3 [N m], force for joint 2 [N]), shape (3,) " \
  "or (N, 3).\n"
#define RPR_PY_ARGS_FRICTION \
  "    friction: the sign of Coulomb friction: \"exact\" (sgn 0 = 0) or \"smooth\" (v / sqrt(v^2 + v_eps^2)).\n"
#define RPR_PY_ARGS_THREADS "    threads: threads for a batch (0: one per core).\n"
#define RPR_PY_ARGS_LIMITS                                                                                      \
  "    lower, upper: joint limits (q1, q2, q3), shape (3,), or None for none (infinite entries: no limit); an " \
  "angle is inside if some q + 2 pi k is.\n"
#define RPR_PY_BATCH \
  "\nA (3,) argument next to (N, 3) ones stands for all N states. Results are float64, shape (N, ...) for a batch.\n"
