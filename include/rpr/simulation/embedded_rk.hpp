/// \file embedded_rk.hpp
/// \brief Adaptive explicit Runge-Kutta pairs on the state x = (q, qd) of a manipulator, with their error estimates,
/// dense output and step-size control: the Dormand-Prince pair 5(4) (Integrator::dopri5) and the Dormand-Prince
/// method 8(5,3) (Integrator::dop853) (docs/simulation.md, "Adaptive Runge-Kutta methods").
///
/// The coefficients, the error estimators, the continuous extensions and the step-size controllers are those of
/// E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential Equations I: Nonstiff Problems", 2nd ed.,
/// Springer 1993, Sect. II.4-II.6, and of their codes DOPRI5 and DOP853 (J. R. Dormand, P. J. Prince, "A family of
/// embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6 (1980) 19-26; P. J. Prince, J. R. Dormand, "High order
/// embedded Runge-Kutta formulae", J. Comp. Appl. Math. 7 (1981) 67-75). On a six-state vector they run on
/// fixed-size Eigen vectors: no allocation, no N_Vector.
///
/// Generic over the right-hand side: \p f is called as `int f(double t, const Vector6d& x, Vector6d& xdot)` and
/// returns 0 on success; any other value aborts the step and is returned. Part of rpr::rpr: no SUNDIALS.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "rpr/core/types.hpp"

namespace rpr {

/// \brief The weights of the error norm of an adaptive step: component i of a local error counts relative to
/// \f$ a_i + r \max(|x_i|, |x^+_i|) \f$ (the tolerances of SimulationOptions: rtol, atol).
struct ErrorTolerances {
  double rtol = 1e-8;
  Vector6d atol = Vector6d::Constant(1e-10);
};

namespace detail {

/// \brief \f$\sqrt{\frac16 \sum_i (e_i / s_i)^2}\f$ with \f$s_i = a_i + r \max(|x_i|, |x^+_i|)\f$: the weighted RMS
/// norm of a local error \p e between the states \p x and \p x1.
inline double weighted_rms(const Vector6d& e, const Vector6d& x, const Vector6d& x1, const ErrorTolerances& tol) {
  double sum = 0;
  for (int i = 0; i < 6; ++i) {
    const double s = tol.atol(i) + tol.rtol * std::max(std::abs(x(i)), std::abs(x1(i)));
    sum += (e(i) / s) * (e(i) / s);
  }
  return std::sqrt(sum / 6.0);
}

}  // namespace detail

/// \brief The Dormand-Prince pair 5(4): seven stages, the last one at the new point (first same as last: six
/// evaluations per step), the fourth-order solution for the error estimate, and Hairer's continuous extension of
/// order 4 (no extra evaluation). The workhorse at moderate tolerances (rtol 1e-4 to 1e-8).
struct DormandPrince54 {
  static constexpr int stages = 7;
  static constexpr int order = 5;
  /// The exponent of the step-size controller, 1 / (error order + 1) - 0.75 beta, and Hairer's stabilisation beta.
  static constexpr double exponent = 0.2 - 0.04 * 0.75, beta = 0.04;
  /// Step-size factor bounds and safety factor of DOPRI5.
  static constexpr double min_factor = 0.2, max_factor = 10.0, safety = 0.9;

  /// The state after one step, its error estimate and what the dense output needs.
  struct Step {
    std::array<Vector6d, stages> k;  ///< the stage derivatives; k[6] = f(t + h, x1), the next step's k[0]
    Vector6d x1;                     ///< the fifth-order solution at t + h
    double error = 0;                ///< the weighted RMS norm of the local error estimate
  };

  /// \brief One step from (t, x) with derivative \p f0 = f(t, x) over h.
  /// \return 0, or the first non-zero value \p f returned.
  template <typename F>
  static int step(F&& f, double t, const Vector6d& x, const Vector6d& f0, double h, const ErrorTolerances& tol,
                  Step& s);

  /// \brief The dense output: the solution at t + theta h, theta in [0, 1], from a completed step.
  /// \f[ x(t + \theta h) = x + \theta\left(\Delta + (1-\theta)\left(h k_1 - \Delta + \theta\left(\Delta - h k_7
  ///     - (h k_1 - \Delta) + (1 - \theta)\, h \sum_j d_j k_j\right)\right)\right),\quad \Delta = x^+ - x \f]
  static Vector6d dense(const Vector6d& x, const Step& s, double h, double theta);
};

/// \brief The Dormand-Prince method 8(5,3) of Hairer's DOP853: twelve stages (eleven new evaluations and the
/// derivative at the new point, first same as last), an error estimate from embedded fifth- and third-order
/// solutions, and a continuous extension of order 7 that takes three evaluations more, made only when a sample or an
/// event falls inside the step. For tight tolerances (rtol 1e-8 and below).
struct DormandPrince853 {
  static constexpr int stages = 12;
  static constexpr int order = 8;
  static constexpr double exponent = 1.0 / 8.0 - 0.2 * 0.04, beta = 0.04;
  static constexpr double min_factor = 1.0 / 3.0, max_factor = 6.0, safety = 0.9;

  struct Step {
    std::array<Vector6d, 16> k;  ///< k[0..11] the stages, k[12] = f(t + h, x1); k[13..15] for the dense output
    Vector6d x1;                 ///< the eighth-order solution at t + h
    double error = 0;            ///< Hairer's combined weighted error norm
    bool dense_ready = false;    ///< k[13..15] and the coefficients below are computed
    std::array<Vector6d, 7> d;   ///< the continuous extension's coefficients F0..F6
  };

  /// \brief One step from (t, x) with derivative \p f0 = f(t, x) over h.
  /// \return 0, or the first non-zero value \p f returned.
  template <typename F>
  static int step(F&& f, double t, const Vector6d& x, const Vector6d& f0, double h, const ErrorTolerances& tol,
                  Step& s);

  /// \brief Prepares the continuous extension of a completed step (three evaluations of \p f).
  /// \return 0, or the first non-zero value \p f returned.
  template <typename F> static int prepare_dense(F&& f, double t, const Vector6d& x, double h, Step& s);

  /// \brief The dense output of a prepared step at t + theta h, theta in [0, 1]:
  /// \f[ x(t + \theta h) = x + \theta(F_0 + (1-\theta)(F_1 + \theta(F_2 + (1-\theta)(F_3 + \theta(F_4
  ///     + (1-\theta)(F_5 + \theta F_6)))))) \f]
  static Vector6d dense(const Vector6d& x, const Step& s, double theta);
};

/// \brief The step size after a step with error norm \p error (accepted when error <= 1), by the controller of
/// Hairer's codes:
/// \f[ h^+ = h / \mathrm{clamp}\left(\varepsilon^{p} / \varepsilon_{old}^{\beta} / s,\ 1/f_{max},\ 1/f_{min}\right) \f]
/// p = the method's exponent, s the safety factor; after a rejection the step only shrinks.
/// \param h the step just taken.
/// \param error its error norm.
/// \param previous_error the error norm of the last accepted step (updated on acceptance; start with 1e-4).
template <class Method> double next_step_size(double h, double error, double& previous_error);

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// x + h sum_j a_j k_j over the first \p n stages.
template <std::size_t K>
EIGEN_ALWAYS_INLINE Vector6d stage_state(const Vector6d& x, double h, const std::array<Vector6d, K>& k, const double* a,
                                         int n) {
  Vector6d sum = a[0] * k[0];
  for (int j = 1; j < n; ++j)
    if (a[j] != 0) sum += a[j] * k[static_cast<std::size_t>(j)];
  return x + h * sum;
}

}  // namespace detail

// Dormand-Prince 5(4): Hairer, Norsett, Wanner, Table II.5.2, and the dense output of Sect. II.6 (DOPRI5's contd5).
template <typename F>
int DormandPrince54::step(F&& f, double t, const Vector6d& x, const Vector6d& f0, double h, const ErrorTolerances& tol,
                          Step& s) {
  static constexpr double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static constexpr double a[7][6] = {{0, 0, 0, 0, 0, 0},
                                     {1.0 / 5, 0, 0, 0, 0, 0},
                                     {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
                                     {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
                                     {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
                                     {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
                                     {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  // b - b_hat: the fifth- minus the fourth-order weights.
  static constexpr double e[7] = {71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
                                  -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
  s.k[0] = f0;
  for (int i = 1; i < 7; ++i) {
    const Vector6d xi = detail::stage_state(x, h, s.k, a[i], i);
    if (const int r = f(t + c[i] * h, xi, s.k[static_cast<std::size_t>(i)])) return r;
    if (i == 6) s.x1 = xi;  // the last stage is at the new point (its weights are b)
  }
  Vector6d err = Vector6d::Zero();
  for (int j = 0; j < 7; ++j)
    if (e[j] != 0) err += e[j] * s.k[static_cast<std::size_t>(j)];
  s.error = detail::weighted_rms(h * err, x, s.x1, tol);
  return 0;
}

inline Vector6d DormandPrince54::dense(const Vector6d& x, const Step& s, double h, double theta) {
  static constexpr double d[7] = {-12715105075.0 / 11282082432.0,  0,
                                  87487479700.0 / 32700410799.0,   -10690763975.0 / 1880347072.0,
                                  701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0,
                                  69997945.0 / 29380423.0};
  const Vector6d delta = s.x1 - x;
  const Vector6d bspl = h * s.k[0] - delta;
  const Vector6d r4 = delta - h * s.k[6] - bspl;
  Vector6d r5 = Vector6d::Zero();
  for (int j = 0; j < 7; ++j)
    if (d[j] != 0) r5 += d[j] * s.k[static_cast<std::size_t>(j)];
  r5 *= h;
  const double theta1 = 1 - theta;
  return x + theta * (delta + theta1 * (bspl + theta * (r4 + theta1 * r5)));
}

namespace detail {

// Dormand-Prince 8(5,3): the coefficients of Hairer's DOP853 (dop853.f), stages 1-12, the weights b (the 13th row,
// whose node is 1), and the three stages 14-16 of the continuous extension.
struct Dop853Table {
  static constexpr double c[16] = {0.0,
                                   0.526001519587677318785587544488e-01,
                                   0.789002279381515978178381316732e-01,
                                   0.118350341907227396726757197510,
                                   0.281649658092772603273242802490,
                                   0.333333333333333333333333333333,
                                   0.25,
                                   0.307692307692307692307692307692,
                                   0.651282051282051282051282051282,
                                   0.6,
                                   0.857142857142857142857142857142,
                                   1.0,
                                   1.0,
                                   0.1,
                                   0.2,
                                   0.777777777777777777777777777778};
  static constexpr double a[16][16] = {
      {},
      {5.26001519587677318785587544488e-2},
      {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
      {2.95875854768068491816892993775e-2, 0, 8.87627564304205475450678981324e-2},
      {2.41365134159266685502369798665e-1, 0, -8.84549479328286085344864962717e-1, 9.24834003261792003115737966543e-1},
      {3.7037037037037037037037037037e-2, 0, 0, 1.70828608729473871279604482173e-1, 1.25467687566822425016691814123e-1},
      {3.7109375e-2, 0, 0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2},
      {3.70920001185047927108779319836e-2, 0, 0, 1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1,
       -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3},
      {6.24110958716075717114429577812e-1, 0, 0, -3.36089262944694129406857109825, -8.68219346841726006818189891453e-1,
       2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
      {4.77662536438264365890433908527e-1, 0, 0, -2.48811461997166764192642586468, -5.90290826836842996371446475743e-1,
       2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
       -2.03312017085086261358222928593e-2},
      {-9.3714243008598732571704021658e-1, 0, 0, 5.18637242884406370830023853209, 1.09143734899672957818500254654,
       -8.14978701074692612513997267357, -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
       2.49360555267965238987089396762, -3.0467644718982195003823669022},
      {2.27331014751653820792359768449, 0, 0, -1.05344954667372501984066689879e1, -2.00087205822486249909675718444,
       -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
       -8.87285693353062954433549289258, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1},
      {5.42937341165687622380535766363e-2, 0, 0, 0, 0, 4.45031289275240888144113950566, 1.89151789931450038304281599044,
       -5.8012039600105847814672114227, 3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
       2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2},
      {5.61675022830479523392909219681e-2, 0, 0, 0, 0, 0, 2.53500210216624811088794765333e-1,
       -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1,
       8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3, -8.298e-3},
      {3.18346481635021405060768473261e-2, 0, 0, 0, 0, 2.83009096723667755288322961402e-2,
       5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0, 0,
       -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4, -3.40465008687404560802977114492e-4,
       1.41312443674632500278074618366e-1},
      {-4.28896301583791923408573538692e-1, 0, 0, 0, 0, -4.69762141536116384314449447206,
       7.68342119606259904184240953878, 4.06898981839711007970213554331, 3.56727187455281109270669543021e-1, 0, 0, 0,
       -1.39902416515901462129418009734e-3, 2.9475147891527723389556272149, -9.15095847217987001081870187138}};
  // The error estimators: the eighth-order weights b minus the third-order ones (bhh at stages 1, 9, 12), and the
  // fifth-order estimator er of DOP853.
  static constexpr double bhh1 = 0.244094488188976377952755905512, bhh2 = 0.733846688281611857341361741547,
                          bhh3 = 0.220588235294117647058823529412e-1;
  static constexpr double er[12] = {0.1312004499419488073250102996e-1,
                                    0,
                                    0,
                                    0,
                                    0,
                                    -0.1225156446376204440720569753e1,
                                    -0.4957589496572501915214079952,
                                    0.1664377182454986536961530415e1,
                                    -0.3503288487499736816886487290,
                                    0.3341791187130174790297318841,
                                    0.8192320648511571246570742613e-1,
                                    -0.2235530786388629525884427845e-1};
  // The continuous extension: F3..F6 = h sum_j d_ij k_j over the 16 stages.
  static constexpr double d[4][16] = {
      {-0.84289382761090128651353491142e1, 0, 0, 0, 0, 0.56671495351937776962531783590,
       -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1, 0.21170345824450282767155149946e1,
       -0.87139158377797299206789907490, 0.22404374302607882758541771650e1, 0.63157877876946881815570249290,
       -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2, -0.91946323924783554000451984436e1,
       -0.44360363875948939664310572000e1},
      {0.10427508642579134603413151009e2, 0, 0, 0, 0, 0.24228349177525818288430175319e3,
       0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3, -0.22113666853125306036270938578e2,
       0.77334326684722638389603898808e1, -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1,
       0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2, -0.93529243588444783865713862664e1,
       0.35816841486394083752465898540e2},
      {0.19985053242002433820987653617e2, 0, 0, 0, 0, -0.38703730874935176555105901742e3,
       -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3, -0.11573902539959630126141871134e2,
       0.68812326946963000169666922661e1, -0.10006050966910838403183860980e1, 0.77771377980534432092869265740,
       -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2, 0.84320405506677161018159903784e2,
       0.11992291136182789328035130030e2},
      {-0.25693933462703749003312586129e2, 0, 0, 0, 0, -0.15418974869023643374053993627e3,
       -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3, 0.93405324183624310003907691704e2,
       -0.37458323136451633156875139351e2, 0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2,
       -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2, -0.39177261675615439165231486172e2,
       -0.14972683625798562581422125276e3}};
};

}  // namespace detail

template <typename F>
int DormandPrince853::step(F&& f, double t, const Vector6d& x, const Vector6d& f0, double h, const ErrorTolerances& tol,
                           Step& s) {
  using T = detail::Dop853Table;
  s.dense_ready = false;
  s.k[0] = f0;
  for (int i = 1; i < 12; ++i) {
    const Vector6d xi = detail::stage_state(x, h, s.k, T::a[i], i);
    if (const int r = f(t + T::c[i] * h, xi, s.k[static_cast<std::size_t>(i)])) return r;
  }
  s.x1 = detail::stage_state(x, h, s.k, T::a[12], 12);
  if (const int r = f(t + h, s.x1, s.k[12])) return r;
  // The error: the fifth-order estimator er, scaled by the third-order one (Hairer's err / sqrt(err + 0.01 err2)).
  Vector6d e5 = Vector6d::Zero(), e3 = Vector6d::Zero();
  for (int j = 0; j < 12; ++j) {
    const Vector6d& kj = s.k[static_cast<std::size_t>(j)];
    if (T::er[j] != 0) e5 += T::er[j] * kj;
    const double b3 = T::a[12][j] - (j == 0 ? T::bhh1 : j == 8 ? T::bhh2 : j == 11 ? T::bhh3 : 0.0);
    if (b3 != 0) e3 += b3 * kj;
  }
  double err5 = 0, err3 = 0;
  for (int i = 0; i < 6; ++i) {
    const double sk = tol.atol(i) + tol.rtol * std::max(std::abs(x(i)), std::abs(s.x1(i)));
    err5 += (e5(i) / sk) * (e5(i) / sk);
    err3 += (e3(i) / sk) * (e3(i) / sk);
  }
  const double denominator = err5 + 0.01 * err3;
  s.error = denominator > 0 ? std::abs(h) * err5 / std::sqrt(6.0 * denominator) : 0.0;
  return 0;
}

template <typename F> int DormandPrince853::prepare_dense(F&& f, double t, const Vector6d& x, double h, Step& s) {
  using T = detail::Dop853Table;
  if (s.dense_ready) return 0;
  for (int i = 13; i < 16; ++i) {
    const Vector6d xi = detail::stage_state(x, h, s.k, T::a[i], i);
    if (const int r = f(t + T::c[i] * h, xi, s.k[static_cast<std::size_t>(i)])) return r;
  }
  const Vector6d delta = s.x1 - x;
  s.d[0] = delta;
  s.d[1] = h * s.k[0] - delta;
  s.d[2] = 2.0 * delta - h * (s.k[12] + s.k[0]);
  for (int r = 0; r < 4; ++r) {
    Vector6d sum = Vector6d::Zero();
    for (int j = 0; j < 16; ++j)
      if (T::d[r][j] != 0) sum += T::d[r][j] * s.k[static_cast<std::size_t>(j)];
    s.d[static_cast<std::size_t>(3 + r)] = h * sum;
  }
  s.dense_ready = true;
  return 0;
}

inline Vector6d DormandPrince853::dense(const Vector6d& x, const Step& s, double theta) {
  const double theta1 = 1 - theta;
  Vector6d y = s.d[6];
  for (int i = 5; i >= 0; --i) y = s.d[static_cast<std::size_t>(i)] + ((i % 2 == 1) ? theta : theta1) * y;
  return x + theta * y;
}

template <class Method> double next_step_size(double h, double error, double& previous_error) {
  const double grow = 1.0 / Method::min_factor, shrink = 1.0 / Method::max_factor;  // bounds of h / h+
  const double e = std::pow(error, Method::exponent);
  if (error <= 1.0) {
    const double factor = std::max(shrink, std::min(grow, e / std::pow(previous_error, Method::beta) / Method::safety));
    previous_error = std::max(error, 1e-4);
    return h / factor;
  }
  return h / std::min(grow, e / Method::safety);  // rejected: never grow
}

}  // namespace rpr
