/// \file import.hpp
/// \brief A URDF robot of R-P-R form as a model of one of the schemes (from_urdf()).
///
/// Import finds the scheme from the geometry alone, for every registered scheme the same way, from what
/// rpr::Scheme<N> states (the slide's axis d2, joint 3's axis u, the pivot p0 and the gripper o3^0 in the column
/// frame): the URDF's frames may differ from rpr's by any constant rotation, its joint origins may sit anywhere on
/// their axes, and its root link may be placed and turned arbitrarily (gravity is turned with it). The joint
/// coordinates are kept: q of the model is q of the URDF.
#pragma once

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/version.hpp"
#include "rpr/io/chain.hpp"
#include "rpr/io/xml.hpp"
#include "rpr/io/urdf/types.hpp"

namespace rpr {

/// \brief The model of the URDF robot \p robot: its scheme, parameters and joint bounds.
///
/// The robot must be one tree whose moving joints are three in a chain from the root: revolute (or continuous),
/// prismatic, revolute. Links fixed to a moving link are part of it; the payload link (with what is fixed to it)
/// is the payload. The scheme is the one whose geometry the joints have at q = 0, up to the tolerance: joint 2 along
/// or across joint 1's axis as the scheme's slide, joint 3's axis as the scheme's u, joint 3's axis through the
/// scheme's pivot, the tip at the scheme's gripper. rpr's base frame has z0 along joint 1's axis and y0 along e_r at
/// q1 = 0; each link's mass, centre of mass and tensor are turned into rpr's frame i. Drives: n and I_rho from the
/// joint's transmission (else 1 and 0), b = damping / n^2, tau_c = friction / |n|.
/// \param robot the robot.
/// \param options the tip and payload links, gravity where the file has none, the tolerance.
/// \throws UrdfError naming the joint or link that matches no scheme, and why for each scheme.
UrdfImport from_urdf(const UrdfRobot& robot, const UrdfImportOptions& options = {});

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// The \<rpr:drive\> of URDF joint \p joint, or null.
inline const UrdfRprDrive* rpr_drive_of(const UrdfRobot& robot, const std::string& joint) {
  if (robot.rpr)
    for (const UrdfRprDrive& d : robot.rpr->drives)
      if (d.joint == joint) return &d;
  return nullptr;
}

/// The \<rpr:limit\> of URDF joint \p joint, or null.
inline const UrdfRprLimit* rpr_limit_of(const UrdfRobot& robot, const std::string& joint) {
  if (robot.rpr)
    for (const UrdfRprLimit& l : robot.rpr->limits)
      if (l.joint == joint) return &l;
  return nullptr;
}

/// \<rpr:drive\> must say what the joint's transmission and \<dynamics\> say (as rpr writes them): a file edited by
/// another tool in one place only is refused rather than read half one way, half the other.
inline void check_rpr_drive(const Drived& given, const Drived& urdf, const UrdfJoint& j) {
  auto agree = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), 1e-300}); };
  const auto fail = [&](const char* what, double a, double b, const char* where) {
    throw UrdfError("joint '" + j.name + "'", std::string("<rpr:drive> has ") + what + " " + xml_number(a) + ", " +
                                                  where + " " + xml_number(b) +
                                                  ": make them agree, or remove <rpr:drive> to read the URDF alone");
  };
  if (!agree(given.gear_ratio, urdf.gear_ratio))
    fail("gear_ratio", given.gear_ratio, urdf.gear_ratio, "its transmission");
  if (!agree(given.rotor_inertia, urdf.rotor_inertia))
    fail("rotor_inertia", given.rotor_inertia, urdf.rotor_inertia, "its transmission");
  const double n = given.gear_ratio;
  if (!agree(n * n * given.viscous, j.damping))
    fail("n^2 viscous", n * n * given.viscous, j.damping, "<dynamics damping>");
  if (!agree(std::abs(n) * given.coulomb, j.friction))
    fail("|n| coulomb", std::abs(n) * given.coulomb, j.friction, "<dynamics friction>");
}

/// Every \<rpr:drive\> and \<rpr:limit\> names one of the three joints of the chain, once.
inline void check_rpr_joints(const UrdfRobot& robot, const UrdfJoint* const (&joint)[3]) {
  if (!robot.rpr) return;
  auto check = [&](const std::string& name, const char* element, int count) {
    bool known = false;
    for (const UrdfJoint* j : joint) known = known || j->name == name;
    if (!known)
      throw UrdfError(std::string("<") + element + " joint='" + name + "'>",
                      "names no joint of the chain ('" + joint[0]->name + "', '" + joint[1]->name + "', '" +
                          joint[2]->name + "')");
    if (count > 1) throw UrdfError(std::string("<") + element + " joint='" + name + "'>", "given twice");
  };
  for (const UrdfRprDrive& d : robot.rpr->drives) {
    int count = 0;
    for (const UrdfRprDrive& e : robot.rpr->drives) count += e.joint == d.joint;
    check(d.joint, "rpr:drive", count);
  }
  for (const UrdfRprLimit& l : robot.rpr->limits) {
    int count = 0;
    for (const UrdfRprLimit& e : robot.rpr->limits) count += e.joint == l.joint;
    check(l.joint, "rpr:limit", count);
  }
}

/// A bound read from a file: none at kNoBound and beyond.
inline double bound_from_urdf(const std::optional<double>& x, double none) {
  return x && std::abs(*x) < kNoBound ? *x : none;
}


inline std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

inline double degrees(double radians) { return radians * 180.0 / kPi; }

inline double angle_between(const Vector3d& a, const Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// The name of the column-frame axis \p a: e_t, e_r or z0 (docs/model.md).
inline const char* column_axis_name(int a) { return a == kX ? "e_t" : (a == kY ? "e_r" : "z0"); }

/// A number for a message, to four digits.
inline std::string brief_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

/// "l2 e_r", "l1 z0": the column-frame vector l1 P1 + l2 P2 + l3 P3 (each P a unit axis or zero) in words.
inline std::string length_formula(const Vector3d& P1, const Vector3d& P2, const Vector3d& P3 = Vector3d::Zero()) {
  std::string out;
  const Vector3d* P[3] = {&P1, &P2, &P3};
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 3; ++i) {
      const double c = (*P[i])(axis);
      if (c == 0) continue;
      out += std::string(out.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ")) +
             (std::abs(c) == 1 ? "" : brief_number(std::abs(c)) + " ") + "l" + std::to_string(i + 1) + " " +
             column_axis_name(axis);
    }
  return out.empty() ? "0" : out;
}

/// The tree of a URDF robot: which joint has each link as its child, the root, the moving link each link is fixed to.
struct UrdfTree {
  std::map<std::string, std::size_t> link_index;
  std::map<std::string, std::size_t> parent_joint;  ///< link name -> index of the joint whose child it is
  std::string root;
  std::map<std::string, std::string> owner;  ///< link -> the moving link it is fixed to (or the root)
  std::map<std::string, Placementd> pose;    ///< link -> its frame in the root link's frame at q = 0
  std::vector<std::size_t> moving;           ///< the moving joints, from the root down the chain
};

inline bool is_moving(const UrdfJoint& j) { return j.type != "fixed"; }

/// The links and joints indexed and checked: each defined once, joints between defined links, of known types, each
/// link the child of one joint at most.
inline void index_links_and_joints(const UrdfRobot& robot, UrdfTree& t) {
  if (robot.links.empty()) throw UrdfError("", "the robot has no links");
  for (std::size_t k = 0; k < robot.links.size(); ++k)
    if (!t.link_index.emplace(robot.links[k].name, k).second)
      throw UrdfError(quoted("link", robot.links[k].name), "defined twice");
  std::map<std::string, std::size_t> joint_index;
  for (std::size_t k = 0; k < robot.joints.size(); ++k) {
    const UrdfJoint& j = robot.joints[k];
    const std::string where = quoted("joint", j.name);
    if (!joint_index.emplace(j.name, k).second) throw UrdfError(where, "defined twice");
    for (const std::string* l : {&j.parent, &j.child})
      if (!t.link_index.count(*l)) throw UrdfError(where, "link '" + *l + "' is not defined");
    if (j.parent == j.child) throw UrdfError(where, "its parent link is its child link");
    const auto [it, fresh] = t.parent_joint.emplace(j.child, k);
    if (!fresh)
      throw UrdfError(quoted("link", j.child),
                      "child of two joints, '" + robot.joints[it->second].name + "' and '" + j.name + "'");
    static const char* const kTypes[] = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
    bool known = false;
    for (const char* type : kTypes) known = known || j.type == type;
    if (!known) throw UrdfError(where, "unknown type '" + j.type + "'");
    if (j.type == "floating" || j.type == "planar")
      throw UrdfError(where, "type " + j.type + ": an R-P-R arm has revolute and prismatic joints only");
  }
}

/// The root link: the one link that is no joint's child.
inline void find_root(const UrdfRobot& robot, UrdfTree& t) {
  std::string roots;
  for (const UrdfLink& l : robot.links)
    if (!t.parent_joint.count(l.name)) {
      roots += (roots.empty() ? "'" : ", '") + l.name + "'";
      if (t.root.empty()) t.root = l.name;
    }
  if (t.root.empty()) throw UrdfError("", "every link is the child of a joint: the joints form a loop");
  if (roots != "'" + t.root + "'") throw UrdfError("", "the robot has several root links (" + roots + "): one tree is");
}

/// Depth first from the root: poses at q = 0 and the moving link each link is fixed to.
inline void pose_links(const UrdfRobot& robot, UrdfTree& t) {
  t.pose[t.root] = Placementd{};
  t.owner[t.root] = t.root;
  std::vector<std::string> stack{t.root};
  while (!stack.empty()) {
    const std::string parent = stack.back();
    stack.pop_back();
    for (std::size_t k = 0; k < robot.joints.size(); ++k) {
      const UrdfJoint& j = robot.joints[k];
      if (j.parent != parent) continue;
      t.pose[j.child] = t.pose[parent] * j.origin.placement();
      t.owner[j.child] = is_moving(j) ? j.child : t.owner[parent];
      stack.push_back(j.child);
    }
  }
  if (t.pose.size() != robot.links.size())
    for (const UrdfLink& l : robot.links)
      if (!t.pose.count(l.name)) throw UrdfError(quoted("link", l.name), "not connected to the root: a loop of joints");
}

/// The moving joints: three, one after the other from the root, revolute, prismatic, revolute.
inline void find_moving_chain(const UrdfRobot& robot, UrdfTree& t) {
  std::string names;
  std::size_t count = 0;
  for (const UrdfJoint& j : robot.joints)
    if (is_moving(j)) names += (count++ ? ", '" : "'") + j.name + "'";
  if (count != 3)
    throw UrdfError("", "the robot has " + std::to_string(count) + " moving joints" +
                            (count ? " (" + names + ")" : std::string()) + ": an R-P-R arm has three, in a chain");
  std::string moved = t.root;  // the moving link the next joint must hang from
  for (int i = 0; i < 3; ++i) {
    std::optional<std::size_t> next;
    for (std::size_t k = 0; k < robot.joints.size(); ++k) {
      const UrdfJoint& j = robot.joints[k];
      if (!is_moving(j) || t.owner[j.parent] != moved) continue;
      if (next)
        throw UrdfError(quoted("joint", j.name), "moves link '" + moved + "' as joint '" + robot.joints[*next].name +
                                                     "' does: the three joints of an R-P-R arm form one chain");
      next = k;
    }
    if (!next) {
      std::string off;  // a moving joint that is not in the chain so far
      for (std::size_t k = 0; k < robot.joints.size() && off.empty(); ++k)
        if (is_moving(robot.joints[k]) && std::count(t.moving.begin(), t.moving.end(), k) == 0)
          off = robot.joints[k].name;
      throw UrdfError(quoted("joint", off),
                      "does not hang from link '" + moved + "': the three joints of an R-P-R arm form one chain");
    }
    t.moving.push_back(*next);
    moved = robot.joints[*next].child;
  }
  static const char* const kWanted[3] = {"revolute", "prismatic", "revolute"};
  for (int i = 0; i < 3; ++i) {
    const UrdfJoint& j = robot.joints[t.moving[i]];
    const bool prismatic = j.type == "prismatic";
    if (prismatic != (kJointTypes[i] == JointType::prismatic))
      throw UrdfError(quoted("joint", j.name), "is joint " + std::to_string(i + 1) + " of the chain and " + j.type +
                                                   ", but joint " + std::to_string(i + 1) + " of every scheme is " +
                                                   kWanted[i] + " (R-P-R)");
  }
}

/// The tree of \p robot with its chain of three moving joints.
/// \throws UrdfError naming the link or joint that breaks it.
inline UrdfTree urdf_tree(const UrdfRobot& robot) {
  UrdfTree t;
  index_links_and_joints(robot, t);
  find_root(robot, t);
  pose_links(robot, t);
  find_moving_chain(robot, t);
  return t;
}

/// The chain's geometry at q = 0 in the root link's frame, as the schemes are matched against it.
struct UrdfChainGeometry {
  std::array<std::string, 3> joint_names;
  Vector3d p1, a1, a2, p3, a3;  ///< joint 1's origin and axis, joint 2's axis, joint 3's origin and axis
  Vector3d tip;                 ///< the gripper O3
  std::string tip_link;
  double scale = 1;  ///< the arm's size [m]
};

/// How the robot is a model of scheme N, or why not.
struct SchemeMatch {
  bool matches = false;
  std::string why;  ///< when not: "joint 'x' ..."
  Placementd base;
  std::array<double, 3> lengths{};
  std::array<bool, 3> measured{};  ///< the lengths the geometry gives
  double departure = 0;
};

/// The column frame (columns e_t, e_r, z0 in the root frame) as a scheme's axes fix it: z0 along joint 1's axis, e_r
/// from the first axis across it, else from the pivot's offset. A failed check leaves the reason in m.why.
struct ColumnFrameFit {
  const UrdfChainGeometry& g;
  double tol;
  std::string scheme;  ///< "scheme N", for the reasons
  SchemeMatch& m;
  std::optional<Matrix3d> R;

  /// Whether axis \p a (of \p who, which \p does that) lies along the column frame's axis \p column_axis: along z0, or
  /// across it, the first axis across z0 fixing e_r; the angle off goes into m.departure.
  bool axis_along(const Vector3d& a, int column_axis, const std::string& who, const char* does) {
    const Vector3d& z = g.a1;
    const double to_z = angle_between(a, z);
    const std::string wanted = who + ": " + scheme + " " + does + " along " + column_axis_name(column_axis);
    if (column_axis == kZ) {
      if (to_z > tol) {
        m.why = wanted + " (joint 1's axis), but its axis is at " + brief_number(degrees(to_z)) + " deg to it" +
                (to_z > kPi - tol ? " (reversed: reversing it changes the sign of the joint's coordinate)" : "");
        return false;
      }
      m.departure = std::max(m.departure, to_z);
      return true;
    }
    if (std::abs(to_z - kPi / 2) > tol) {
      m.why =
          wanted + ", across joint 1's axis, but its axis is at " + brief_number(degrees(to_z)) + " deg to joint 1's";
      return false;
    }
    m.departure = std::max(m.departure, std::abs(to_z - kPi / 2));
    const Vector3d across = (a - a.dot(z) * z).normalized();
    if (!R) {
      // e_t = e_r x z0: the column frame from one of its horizontal axes.
      set_from_e_r(column_axis == kY ? across : Vector3d(z.cross(across)));
      return true;
    }
    const double off = angle_between(across, R->col(column_axis));
    if (off > tol) {
      m.why = wanted + ", but its axis is at " + brief_number(degrees(off)) + " deg to that (e_r is set by " +
              quoted("joint", g.joint_names[1]) + "'s axis" +
              (off > kPi - tol ? "; reversed: reversing it changes the sign of the joint's coordinate)" : ")");
      return false;
    }
    m.departure = std::max(m.departure, off);
    return true;
  }

  /// No axis across z0 (a vertical slide and a vertical joint 3): e_r from the pivot's offset from joint 1's axis. The
  /// pivot's horizontal direction h = h_t e_t + h_r e_r (column frame, \p pivot: P1 + P2) lies along `toward` in the
  /// root frame. \return false (m.why set) if neither gives a direction.
  bool from_pivot_offset(const Vector3d& pivot, const std::string& arm) {
    const Vector3d& z = g.a1;
    const std::string j3 = quoted("joint", g.joint_names[2]);
    const Vector3d h = Vector3d(pivot.x(), pivot.y(), 0), d = g.p3 - g.p1;
    const Vector3d across = d - d.dot(z) * z;
    if (h.norm() == 0) {
      m.why = j3 + ": " + scheme + " has no axis across joint 1's to set e_r by";
      return false;
    }
    if (across.norm() <= tol * g.scale) {
      m.why = j3 + ": its axis is joint 1's axis, but " + scheme + " has it " + arm + " away (the arm)";
      return false;
    }
    const Vector3d toward = across.normalized(), hn = h.normalized();
    set_from_e_r(hn.y() * toward - hn.x() * toward.cross(z));
    return true;
  }

 private:
  void set_from_e_r(const Vector3d& e_r) {
    Matrix3d frame;
    frame << e_r.cross(g.a1), e_r, g.a1;
    R = frame;
  }
};

/// The pivot on joint 3's axis and the gripper, linear in the unknowns x = (h, t, l1, l2, l3): the base origin's
/// height h along z0, the pivot's place t on joint 3's axis and the lengths:
/// \f$ p_1 + h z + R (l_1 P_1 + l_2 P_2) = p_3 + t a_3,\; p_1 + h z + R (l_1 P_1 + l_2 P_2 + l_3 o_3) = tip \f$.
struct PlacementSystem {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Unknowns = Eigen::Matrix<double, 5, 1>;
  Eigen::Matrix<double, 6, 5> A = Eigen::Matrix<double, 6, 5>::Zero();
  Vector6 b = Vector6::Zero();

  PlacementSystem(const UrdfChainGeometry& g, const Matrix3d& R, const Vector3d& P1, const Vector3d& P2,
                  const Vector3d& o3) {
    A.col(0) << g.a1, g.a1;
    A.col(1) << -g.a3, Vector3d::Zero();
    A.col(2) << R * P1, R * P1;
    A.col(3) << R * P2, R * P2;
    A.col(4) << Vector3d::Zero(), R * o3;
    b << g.p3 - g.p1, g.tip - g.p1;
  }

  /// Least squares on the unknowns \p cols against \p rhs. \return false if their columns are dependent.
  bool solve(const std::vector<int>& cols, const Vector6& rhs, Eigen::VectorXd& x) const {
    Eigen::MatrixXd Ac(6, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) Ac.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ac);
    if (qr.rank() < static_cast<Eigen::Index>(cols.size())) return false;
    x = qr.solve(rhs);
    return true;
  }

  /// The unknowns with x on \p cols and \p fixed elsewhere.
  static Unknowns scatter(const std::vector<int>& cols, const Eigen::VectorXd& x, Unknowns fixed) {
    for (std::size_t k = 0; k < cols.size(); ++k) fixed(cols[k]) = x(static_cast<Eigen::Index>(k));
    return fixed;
  }
};

/// Where the base origin's height is free and joint 1's origin is at or above the pivot, the length whose column is
/// z0's (it sets the pivot's height) comes out <= 0: it is then set to the longest of the others the geometry gives,
/// and the base origin's height follows. Along joint 1's axis the base origin changes no dynamics, only where rpr's
/// frames sit.
template <int N>
void set_height_by_length(const PlacementSystem& sys, const std::vector<int>& columns, double tol_length,
                          PlacementSystem::Unknowns& full) {
  for (int i = 0; i < 3; ++i) {
    if (sys.A.col(2 + i) != sys.A.col(0) || full(2 + i) > tol_length) continue;
    double longest = 0;
    for (int k = 0; k < 3; ++k)
      if (k != i && Scheme<N>::uses_length[k]) longest = std::max(longest, full(2 + k));
    std::vector<int> fixed_length;
    for (const int c : columns)
      if (c != 2 + i) fixed_length.push_back(c);
    Eigen::VectorXd x;
    if (!sys.solve(fixed_length, sys.b - sys.A.col(2 + i) * longest, x)) return;
    full = PlacementSystem::scatter(fixed_length, x, PlacementSystem::Unknowns::Zero());
    full(2 + i) = longest;
  }
}

/// The unknowns of \p sys. Where the base origin's height is free (the scheme sets the pivot's height by a length),
/// it is fixed by the lengths of \<rpr:model\> where the file has it, else by set_height_by_length().
/// \return them, or nothing if the joints leave them undetermined.
template <int N>
std::optional<PlacementSystem::Unknowns> solve_placement(const PlacementSystem& sys, const UrdfRprModel* given,
                                                         double tol_length) {
  std::vector<int> columns;
  for (int c = 0; c < 5; ++c)
    if (c < 2 || sys.A.col(c).norm() > 0) columns.push_back(c);
  Eigen::VectorXd x;
  if (sys.solve(columns, sys.b, x)) return PlacementSystem::scatter(columns, x, PlacementSystem::Unknowns::Zero());
  if (given != nullptr) {
    PlacementSystem::Vector6 rhs = sys.b;
    PlacementSystem::Unknowns full = PlacementSystem::Unknowns::Zero();
    for (int i = 0; i < 3; ++i) {
      rhs -= sys.A.col(2 + i) * given->lengths[i];
      full(2 + i) = sys.A.col(2 + i).norm() > 0 ? given->lengths[i] : 0.0;
    }
    if (!sys.solve({0, 1}, rhs, x)) return std::nullopt;
    return PlacementSystem::scatter({0, 1}, x, full);
  }
  const std::vector<int> without_height(columns.begin() + 1, columns.end());
  if (!sys.solve(without_height, sys.b, x)) return std::nullopt;
  PlacementSystem::Unknowns full = PlacementSystem::scatter(without_height, x, PlacementSystem::Unknowns::Zero());
  set_height_by_length<N>(sys, columns, tol_length, full);
  return full;
}

/// Matches the geometry \p g against scheme N: the slide's axis, joint 3's axis, the pivot on joint 3's axis, the
/// gripper at the pivot plus o3^0 (the column frame of docs/model.md at q = 0).
template <int N> SchemeMatch match_scheme(const UrdfChainGeometry& g, double tol, const UrdfRprModel* given) {
  using T = Scheme<N>;
  SchemeMatch m;
  const std::string scheme = "scheme " + std::to_string(N);
  const std::string j3 = quoted("joint", g.joint_names[2]);
  const double tol_length = tol * g.scale;
  auto fail = [&](const std::string& why) {
    m.why = why;
    return m;
  };
  const Vector3d P1 = T::template pivot0<double>(1.0, 0.0), P2 = T::template pivot0<double>(0.0, 1.0);
  const Vector3d o3 = T::template gripper0<double>(1.0);
  ColumnFrameFit frame{g, tol, scheme, m, std::nullopt};
  if (!frame.axis_along(g.a2, T::slide_axis, quoted("joint", g.joint_names[1]), "slides")) return m;
  if (!frame.axis_along(g.a3, T::joint3_axis, j3, "turns")) return m;
  if (!frame.R && !frame.from_pivot_offset(P1 + P2, length_formula(P1, P2))) return m;
  const PlacementSystem sys(g, *frame.R, P1, P2, o3);
  const std::optional<PlacementSystem::Unknowns> full = solve_placement<N>(sys, given, tol_length);
  if (!full) return fail("the joints leave " + scheme + " undetermined");
  const Eigen::Matrix<double, 6, 1> residual = sys.A * *full - sys.b;
  const double pivot_off = residual.head<3>().norm(), tip_off = residual.tail<3>().norm();
  if (pivot_off > tol_length)
    return fail(j3 + ": " + scheme + " has joint 3's axis through the pivot at " + length_formula(P1, P2) +
                " from the base origin (on joint 1's axis) at q2 = 0, but the axis misses every such point by " +
                brief_number(pivot_off) + " m");
  if (tip_off > tol_length)
    return fail(quoted("link", g.tip_link) + ": " + scheme + " has the gripper at " +
                length_formula(Vector3d::Zero(), Vector3d::Zero(), o3) + " from the pivot at q = 0, but the link is " +
                brief_number(tip_off) + " m from any such point");
  m.departure = std::max(m.departure, std::max(pivot_off, tip_off) / g.scale);
  for (int i = 0; i < 3; ++i) {
    m.measured[i] = T::uses_length[i];
    m.lengths[i] = (*full)(2 + i);
    if (T::uses_length[i] && !(m.lengths[i] > tol_length))
      return fail((i == 2 ? quoted("link", g.tip_link) : j3) + ": " + scheme + " needs l" + std::to_string(i + 1) +
                  " > 0, the joints give " + brief_number(m.lengths[i]) +
                  " m (where it is negative, the axis that sets e_r points the other way; reversing it changes the "
                  "sign of its joint's coordinate)");
  }
  m.base = Placementd{*frame.R, g.p1 + (*full)(0) * g.a1};
  m.matches = true;
  return m;
}

/// The leaves of the links fixed to link 3 (without link 3 itself and without the payload's links).
inline std::vector<std::string> tip_candidates(const UrdfRobot& robot, const UrdfTree& t, const std::string& link3,
                                               const std::function<bool(const std::string&)>& in_payload) {
  std::vector<std::string> out;
  for (const UrdfLink& l : robot.links) {
    if (l.name == link3 || t.owner.at(l.name) != link3 || in_payload(l.name)) continue;
    bool leaf = true;
    for (const UrdfJoint& j : robot.joints) leaf = leaf && !(j.parent == l.name && !in_payload(j.child));
    if (leaf) out.push_back(l.name);
  }
  return out;
}

}  // namespace detail

namespace detail {

/// Whether \p link is the payload's link or fixed below it.
inline bool in_payload(const UrdfRobot& robot, const UrdfTree& t, const UrdfImport& out, const std::string& link) {
  if (out.payload.empty()) return false;
  for (std::string l = link;;) {
    if (l == out.payload) return true;
    const auto it = t.parent_joint.find(l);
    if (it == t.parent_joint.end()) return false;
    l = robot.joints[it->second].parent;
  }
}

/// The payload's link and the gripper's link (as \p options name them, else found in the tree), both fixed to link 3.
inline void find_payload_and_tip(const UrdfRobot& robot, const UrdfTree& t, const std::string& link3,
                                 const UrdfImportOptions& options, UrdfImport& out) {
  // The payload: a link fixed to link 3, with what is fixed to it.
  if (!options.payload_link.empty() && t.link_index.count(options.payload_link)) {
    out.payload = options.payload_link;
    if (t.owner.at(out.payload) != link3 || out.payload == link3)
      throw UrdfError(quoted("link", out.payload),
                      "the payload must be fixed to link 3 ('" + link3 + "'), but it " +
                          (out.payload == link3 ? "is link 3" : "moves with '" + t.owner.at(out.payload) + "'"));
  }
  auto payload = [&](const std::string& link) { return in_payload(robot, t, out, link); };

  // The gripper: the tip link's origin.
  if (!options.tip_link.empty()) {
    if (!t.link_index.count(options.tip_link)) throw UrdfError(quoted("link", options.tip_link), "not defined");
    if (t.owner.at(options.tip_link) != link3)
      throw UrdfError(quoted("link", options.tip_link), "the gripper's link must be fixed to link 3 ('" + link3 +
                                                            "'), but it moves with '" + t.owner.at(options.tip_link) +
                                                            "'");
    out.tip = options.tip_link;
  } else {
    const std::vector<std::string> c = tip_candidates(robot, t, link3, payload);
    if (c.size() != 1) {
      std::string list;
      for (const std::string& n : c) list += (list.empty() ? "'" : ", '") + n + "'";
      throw UrdfError(quoted("link", link3),
                      c.empty() ? "no link is fixed to it to mark the gripper: add one at the gripper, or name the "
                                  "gripper's link (the tip link)"
                                : "several links fixed to it could mark the gripper (" + list +
                                      "): name the gripper's link (the tip link)");
    }
    out.tip = c.front();
  }
}

/// The chain's axes and points at q = 0 in the root link's frame, and the arm's size.
inline UrdfChainGeometry chain_geometry(const UrdfTree& t, const UrdfJoint* const (&joint)[3], const std::string& tip) {
  UrdfChainGeometry g;
  for (int i = 0; i < 3; ++i) g.joint_names[i] = joint[i]->name;
  for (int i = 0; i < 3; ++i) {
    const Vector3d a = joint[i]->axis;
    if (!(a.norm() > 0) || !a.allFinite()) throw UrdfError(quoted("joint", joint[i]->name), "its axis is zero");
  }
  const Placementd J1 = t.pose.at(joint[0]->parent) * joint[0]->origin.placement();
  const Placementd J2 = t.pose.at(joint[1]->parent) * joint[1]->origin.placement();
  const Placementd J3 = t.pose.at(joint[2]->parent) * joint[2]->origin.placement();
  g.p1 = J1.translation;
  g.a1 = (J1.rotation * joint[0]->axis).normalized();
  g.a2 = (J2.rotation * joint[1]->axis).normalized();
  g.p3 = J3.translation;
  g.a3 = (J3.rotation * joint[2]->axis).normalized();
  g.tip = t.pose.at(tip).translation;
  g.tip_link = tip;
  g.scale = std::max({(g.p3 - g.p1).norm(), (g.tip - g.p3).norm(), (g.tip - g.p1).norm()});
  if (!(g.scale > 0)) throw UrdfError(quoted("link", tip), "the gripper, joint 1 and joint 3 are at one point");
  return g;
}

/// The scheme whose geometry the chain has: the one \<rpr:model\> names, else the first that matches; sets
/// out.scheme, out.departure and out.base.
inline SchemeMatch find_scheme(const UrdfRobot& robot, const UrdfChainGeometry& g, const UrdfImportOptions& options,
                               UrdfImport& out) {
  const int named = robot.rpr ? robot.rpr->scheme : 0;
  if (named < 0 || named > kSchemeCount)
    throw UrdfError("rpr:model", "scheme " + std::to_string(named) + ": must be " + scheme_numbers());
  SchemeMatch match;
  std::string reasons;
  for (int n = 1; n <= kSchemeCount && !match.matches; ++n) {
    if (named != 0 && n != named) continue;
    const SchemeMatch m = visit_scheme(n, [&](auto s) {
      return match_scheme<decltype(s)::value>(g, options.tolerance, robot.rpr ? &*robot.rpr : nullptr);
    });
    if (m.matches) {
      match = m;
      out.scheme = n;
    } else {
      reasons += (reasons.empty() ? "" : "; ") + m.why;
    }
  }
  if (!match.matches)
    throw UrdfError("", (named ? "not scheme " + std::to_string(named) + " (which <rpr:model> names): "
                               : std::string("no scheme matches: ")) +
                            reasons);
  out.departure = match.departure;
  out.base = match.base;
  return match;
}

/// The lengths: measured; the one the kinematics do not use from \<rpr:model\>, else the longest of the others; and
/// gravity and the friction regularisation.
inline void import_lengths(const UrdfRobot& robot, const SchemeMatch& match, const UrdfChainGeometry& g,
                           const UrdfImportOptions& options, UrdfImport& out) {
  Parametersd& p = out.parameters;
  double longest = 0;
  for (int i = 0; i < 3; ++i)
    if (match.measured[i]) longest = std::max(longest, match.lengths[i]);
  static const char* const kLength[3] = {"l1", "l2", "l3"};
  for (int i = 0; i < 3; ++i) {
    if (match.measured[i]) {
      // The file's digits where <rpr:model> has the length the joints give.
      p.lengths[i] = match.lengths[i];
      if (robot.rpr && std::abs(robot.rpr->lengths[i] - p.lengths[i]) > options.tolerance * g.scale)
        throw UrdfError("rpr:model", std::string("gives ") + kLength[i] + " = " +
                                         brief_number(robot.rpr->lengths[i]) + " m, but the joints give " +
                                         brief_number(p.lengths[i]) + " m");
      if (robot.rpr) p.lengths[i] = robot.rpr->lengths[i];
    } else {
      p.lengths[i] = robot.rpr ? robot.rpr->lengths[i] : longest;
    }
  }
  p.gravity = out.base.rotation.transpose() * (robot.rpr ? robot.rpr->gravity : options.gravity);
  if (robot.rpr) p.friction_regularisation = robot.rpr->friction_regularisation;
}

/// The bodies: each moving link with what is fixed to it, in the root frame at q = 0, then in rpr's frame i.
inline void import_bodies(const UrdfRobot& robot, const UrdfTree& t, const UrdfJoint* const (&joint)[3],
                          UrdfImport& out) {
  Parametersd& p = out.parameters;
  const std::array<Placementd, 3> C = constant_link_transforms(out.scheme, p.lengths);
  const Placementd F[3] = {out.base * C[0], out.base * C[0] * C[1], out.base * C[0] * C[1] * C[2]};
  std::array<RigidBodyd, 4> bodies{};  // links 1-3 and the payload, root frame
  for (const UrdfLink& l : robot.links) {
    if (!l.inertial) continue;
    const std::string& owner = t.owner.at(l.name);
    int k = -1;
    for (int i = 0; i < 3; ++i)
      if (owner == joint[i]->child) k = i;
    if (k == 2 && in_payload(robot, t, out, l.name)) k = 3;
    if (k < 0) continue;  // fixed to the root: it does not move
    bodies[k] = combine_bodies(transform_body(t.pose.at(l.name), l.inertial->body()), bodies[k]);
  }
  for (int k = 0; k < 4; ++k) {
    RigidBodyd b = transform_body(F[std::min(k, 2)].inverse(), bodies[k]);
    b.inertia = 0.5 * (b.inertia + b.inertia.transpose());
    if (k == 3 && !(b.mass > 0)) b = RigidBodyd{};  // no payload
    if (k < 3) {
      if (!(b.mass > 0))
        throw UrdfError(quoted("link", joint[k]->child), "has no mass, nor has anything fixed to it: rpr's link " +
                                                             std::to_string(k + 1) + " needs mass > 0");
      p.links[k] = b;
    } else {
      p.payload = b;
    }
  }
}

/// The drives: the transmission's ratio and rotor, the joint's friction turned to the motor side, or \<rpr:drive\>
/// whole; the joint bounds of \<limit\>; the model's limits from \<rpr:limit\>, else from \<limit\>.
inline void import_drives_and_limits(const UrdfRobot& robot, const UrdfJoint* const (&joint)[3], UrdfImport& out) {
  Parametersd& p = out.parameters;
  for (int i = 0; i < 3; ++i) {
    const UrdfJoint& j = *joint[i];
    Drived& d = p.drives[i];
    for (const UrdfTransmission& tr : robot.transmissions) {
      if (tr.joint != j.name) continue;
      const std::string where = quoted("transmission", tr.name);
      if (tr.mechanical_reduction && tr.gear_ratio &&
          std::abs(*tr.mechanical_reduction - *tr.gear_ratio) > 1e-12 * std::abs(*tr.gear_ratio))
        throw UrdfError(where, "mechanicalReduction " + xml_number(*tr.mechanical_reduction) +
                                   " and drake:gear_ratio " + xml_number(*tr.gear_ratio) + " differ");
      if (tr.gear_ratio)
        d.gear_ratio = *tr.gear_ratio;
      else if (tr.mechanical_reduction)
        d.gear_ratio = *tr.mechanical_reduction;
      if (tr.rotor_inertia) d.rotor_inertia = *tr.rotor_inertia;
      if (!(d.gear_ratio != 0) || !std::isfinite(d.gear_ratio))
        throw UrdfError(where,
                        "gear ratio " + xml_number(d.gear_ratio) + ": must be a finite number other than 0");
    }
    d.viscous = j.damping / (d.gear_ratio * d.gear_ratio);
    d.coulomb = j.friction / std::abs(d.gear_ratio);
    if (const UrdfRprDrive* given = rpr_drive_of(robot, j.name)) {
      check_rpr_drive(given->drive, d, j);
      d = given->drive;
      out.drive_from_rpr[i] = true;
    }
    if (j.limit) {
      if (j.type != "continuous") {
        out.bounds.position.lower(i) =
            bound_from_urdf(j.limit->lower, -std::numeric_limits<double>::infinity());
        out.bounds.position.upper(i) = bound_from_urdf(j.limit->upper, std::numeric_limits<double>::infinity());
      }
      out.bounds.velocity(i) = bound_from_urdf(j.limit->velocity, std::numeric_limits<double>::infinity());
      out.bounds.effort(i) = bound_from_urdf(j.limit->effort, std::numeric_limits<double>::infinity());
    }
    // The model's limits: whole from <rpr:limit>, else what URDF's <limit> holds (range and speed).
    if (const UrdfRprLimit* given = rpr_limit_of(robot, j.name)) {
      p.limits[i] = given->limit;
      out.limits_from_rpr[i] = true;
    } else {
      p.limits[i] = JointLimit(out.bounds.position.lower(i), out.bounds.position.upper(i))
                        .with_velocity(out.bounds.velocity(i));
    }
  }
  check_rpr_joints(robot, joint);
}

/// A URDF's inertials hold the links with the drives that ride on them (to_urdf() writes links_with_drives()); the
/// drives that \<rpr:drive\> gives with a mass come off again, so that the model's links are the bare links.
inline void take_off_drive_masses(const UrdfJoint* const (&joint)[3], UrdfImport& out) {
  Parametersd& p = out.parameters;
  try {
    p.links = links_without_drives(p.links, p);
  } catch (const ParameterError& e) {
    const int i = e.field()[6] - '0';  // "links[i].mass"
    throw UrdfError(quoted("link", joint[i]->child), std::string("its inertial mass, less the <rpr:drive> masses: ") + e.what());
  }
}

/// The physics, as Model validates it, with the field turned into the URDF element it came from.
inline void validate_import(const UrdfImport& out, const UrdfJoint* const (&joint)[3]) {
  const Parametersd& p = out.parameters;
  try {
    with_model(out.scheme, p, [](const auto&) { return 0; });
  } catch (const ParameterError& e) {
    const std::string& f = e.field();
    std::string element;
    for (int i = 0; i < 3; ++i) {
      const std::string n = "[" + std::to_string(i) + "]";
      if (f.rfind("links" + n, 0) == 0) element = quoted("link", joint[i]->child);
      if (f.rfind("drives" + n, 0) == 0) element = quoted("joint", joint[i]->name);
      if (f.rfind("limits" + n, 0) == 0) element = quoted("joint", joint[i]->name);
    }
    if (f.rfind("payload", 0) == 0) element = quoted("link", out.payload);
    throw UrdfError(element, std::string("as rpr's ") + e.what());
  }
}

}  // namespace detail

inline UrdfImport from_urdf(const UrdfRobot& robot, const UrdfImportOptions& options) {
  const detail::UrdfTree t = detail::urdf_tree(robot);
  UrdfImport out;
  out.root = t.root;
  const UrdfJoint* joint[3];
  for (int i = 0; i < 3; ++i) {
    joint[i] = &robot.joints[t.moving[i]];
    out.joints[i] = joint[i]->name;
  }
  detail::find_payload_and_tip(robot, t, joint[2]->child, options, out);
  const detail::UrdfChainGeometry g = detail::chain_geometry(t, joint, out.tip);
  const detail::SchemeMatch match = detail::find_scheme(robot, g, options, out);
  detail::import_lengths(robot, match, g, options, out);
  detail::import_bodies(robot, t, joint, out);
  detail::import_drives_and_limits(robot, joint, out);
  detail::take_off_drive_masses(joint, out);
  detail::validate_import(out, joint);
  return out;
}

}  // namespace rpr
