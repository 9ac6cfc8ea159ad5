/// \file drive_mass.hpp
/// \brief The drives' own masses in the links: each drive (its motor's and gearbox's mass) is a point mass on the link
/// it rides on, so that the heavier motor of joint 3, carried by the slide, loads joints 1 and 2 (docs/model.md,
/// "Drive masses").
///
/// The dynamics see a link together with the drives mounted on it: links_with_drives() adds the point masses to the
/// link's mass, first moment and inertia (the parallel-axis theorem), and the model folds its coefficients from that;
/// the robot descriptions export the same bodies. links_without_drives() takes them off again (the import of rpr's own
/// URDF, which names the drives' masses).
#pragma once

#include <array>
#include <string>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/core/scalar.hpp"
#include "rpr/parameters/parameters.hpp"

namespace rpr {

/// \brief Where drive \p j rides when its Drive::mount is not given: on the link before its joint, at that link's
/// frame origin (drive 1 on the base, drive 2 at O1 on link 1, drive 3 at O2 on link 2).
/// \param j the drive, 0-based (0 moves joint 1).
inline DriveMount default_drive_mount(int j) { return DriveMount::on_link(j); }

/// \brief Where drive \p j of \p p rides: its Drive::mount, or default_drive_mount().
/// \param p the parameters.
/// \param j the drive, 0-based.
template <typename Scalar> DriveMount drive_mount(const Parameters<Scalar>& p, int j);

/// \brief The links with the drives that ride on them: link i's mass, centre of mass and inertia about it, with
/// every drive mounted on link i + 1 as a point mass at its mount.
///
/// \f[ m = m_i + \sum_d m_d,\quad c = \frac{m_i c_i + \sum_d m_d p_d}{m},\quad
///     I = I_i + m_i\,(|r_i|^2 E - r_i r_i^T) + \sum_d m_d\,(|r_d|^2 E - r_d r_d^T),\ r = x - c \f]
/// A link that carries no drive mass is returned exactly as given (the sums are not formed).
/// \param p the parameters (links and drives).
template <typename Scalar> std::array<RigidBody<Scalar>, 3> links_with_drives(const Parameters<Scalar>& p);

/// \brief The inverse of links_with_drives(): the bare links from the bodies that carry the drives of \p p.
///
/// \param bodies the links with their drives (e.g. a URDF's inertials).
/// \param p the drives (their masses and mounts); its links are not read.
/// \throws ParameterError("links[i].mass") if a body is not heavier than the drives it carries.
template <typename Scalar>
std::array<RigidBody<Scalar>, 3> links_without_drives(const std::array<RigidBody<Scalar>, 3>& bodies,
                                                      const Parameters<Scalar>& p);

// ---- implementation ------------------------------------------------------------------------------------------------

template <typename Scalar> DriveMount drive_mount(const Parameters<Scalar>& p, int j) {
  const auto& mount = p.drives[static_cast<std::size_t>(j)].mount;
  return mount ? *mount : default_drive_mount(j);
}

namespace detail {

/// The inertia of a point mass \p m at \p r about the origin: m (|r|^2 E - r r^T).
template <typename Scalar> Matrix3<Scalar> point_inertia(const Scalar& m, const Vector3<Scalar>& r) {
  return m * (r.squaredNorm() * Matrix3<Scalar>::Identity() - r * r.transpose());
}

/// Link \p i's body with the drives on it added (\p sign = +1) or taken off (\p sign = -1).
template <typename Scalar>
RigidBody<Scalar> shift_drive_masses(const RigidBody<Scalar>& body, const Parameters<Scalar>& p, int i, int sign) {
  Scalar added{0};
  Vector3<Scalar> moment = Vector3<Scalar>::Zero();
  bool any = false;
  for (int j = 0; j < 3; ++j) {
    const DriveMount mount = drive_mount(p, j);
    const double m = p.drives[static_cast<std::size_t>(j)].mass();
    if (mount.link != i + 1 || m == 0) continue;
    any = true;
    added += Scalar(m);
    moment += Scalar(m) * mount.position.template cast<Scalar>();
  }
  if (!any) return body;
  const Scalar mass = body.mass + Scalar(sign) * added;
  if (!(value_of(mass) > 0))
    throw ParameterError("links[" + std::to_string(i) + "].mass",
                         "the body (" + format_number(value_of(body.mass)) + " kg) is not heavier than the drives it " +
                             "carries (" + format_number(value_of(added)) + " kg)");
  RigidBody<Scalar> out;
  out.mass = mass;
  out.com = (body.mass * body.com + Scalar(sign) * moment) / mass;
  // Both about the origin of frame i, then about the new centre of mass.
  Matrix3<Scalar> about_origin = body.inertia + point_inertia(body.mass, body.com);
  for (int j = 0; j < 3; ++j) {
    const DriveMount mount = drive_mount(p, j);
    const double m = p.drives[static_cast<std::size_t>(j)].mass();
    if (mount.link != i + 1 || m == 0) continue;
    about_origin += Scalar(sign) * point_inertia(Scalar(m), Vector3<Scalar>(mount.position.template cast<Scalar>()));
  }
  out.inertia = about_origin - point_inertia(mass, out.com);
  return out;
}

}  // namespace detail

template <typename Scalar> std::array<RigidBody<Scalar>, 3> links_with_drives(const Parameters<Scalar>& p) {
  std::array<RigidBody<Scalar>, 3> out;
  for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = detail::shift_drive_masses(p.links[static_cast<std::size_t>(i)], p, i, +1);
  return out;
}

template <typename Scalar>
std::array<RigidBody<Scalar>, 3> links_without_drives(const std::array<RigidBody<Scalar>, 3>& bodies,
                                                      const Parameters<Scalar>& p) {
  std::array<RigidBody<Scalar>, 3> out;
  for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = detail::shift_drive_masses(bodies[static_cast<std::size_t>(i)], p, i, -1);
  return out;
}

}  // namespace rpr
