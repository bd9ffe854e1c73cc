#pragma once
// The vanes (SPEC §1): `count` one-sided rectangles evenly spaced about +z, turning at Omega.
// Vane 0 defines the output frame ("vane frame": x' radial along it, y' normal on the side it
// pushes, z vertical), equal to the lab frame at t = 0. Each vane k lies at angle 2 pi k / count
// ahead of vane 0 and may be pitched: its plane turned by `pitch` about its radial axis, so that its
// normal is cos(pitch) y' + sin(pitch) z. In its own plane a vane spans x' in [0, Lp] and, along
// its in-plane "up" direction, [z_min, z_max]. Geometry only: the physics is in contact_law.hpp.
#include <array>
#include <cmath>

#include "vec3.hpp"

namespace vanedem {

// An orthonormal frame turning about +z, a vane's: radial along it, normal to it on the side it
// pushes, up in its plane (vertical unless the vane is pitched); components along those three.
struct TurningFrame {
  Vec3 radial, normal, up;
  Vec3 to_local(const Vec3& v) const { return {v.dot(radial), v.dot(normal), v.dot(up)}; }
  Vec3 to_lab(const Vec3& v) const { return v.x() * radial + v.y() * normal + v.z() * up; }
};

struct Vane {
  double omega;         // rad/s
  double length;        // m
  double z_min, z_max;  // m, in the vane's plane along its up direction
  int count = 1;
  double pitch = 0.0;      // rad
  double cos_pitch = 1.0;  // cos(pitch), kept with it

  // The output frame (the vane frame: vane 0, not pitched) at time t: radial, normal, vertical.
  TurningFrame frame(double t) const {
    const double th = omega * t;
    const double c = std::cos(th), s = std::sin(th);
    return {Vec3(c, s, 0.0), Vec3(-s, c, 0.0), Vec3(0.0, 0.0, 1.0)};
  }

  // Vane k's own frame at time t.
  TurningFrame blade(int k, double t) const {
    const double th = omega * t + 2.0 * M_PI * k / count;
    const double c = std::cos(th), s = std::sin(th), cp = std::cos(pitch), sp = std::sin(pitch);
    const Vec3 radial(c, s, 0.0), flat_normal(-s, c, 0.0), up(0.0, 0.0, 1.0);
    return {radial, cp * flat_normal + sp * up, -sp * flat_normal + cp * up};
  }

  // Does a bead of radius r with local position q (in a blade's frame) touch that vane? When its
  // centre is on the pushing side within r of the plane and its projection lies on the rectangle.
  bool touches(const Vec3& q, double r) const {
    return q.y() >= 0.0 && q.y() < r && q.x() >= 0.0 && q.x() <= length && q.z() >= z_min &&
           q.z() <= z_max;
  }
  // How far inside each condition of touches() the bead is (m, all >= 0 while it touches; the
  // first is the overlap r - q.y), for the instant a contact began or ended (partial_step.hpp).
  // The pushing side, q.y >= 0, is not among them: a bead crosses the plane in one step only in a
  // run that blows up.
  std::array<double, 5> touch_margins(const Vec3& q, double r) const {
    return {r - q.y(), q.x(), length - q.x(), q.z() - z_min, z_max - q.z()};
  }
  // Has a bead at lab position x left the vanes for good: beyond the tips' radius, or below or
  // above the vanes' vertical extent?
  bool beyond(const Vec3& x) const {  // (| rather than ||: three compares, no branch)
    return (x.x() * x.x() + x.y() * x.y() > length * length) | (x.z() < z_min * cos_pitch) |
           (x.z() > z_max * cos_pitch);
  }
  // How far from beyond() the bead is (m^2 for the radius, m for the heights; all >= 0 until it
  // has left).
  std::array<double, 3> stay_margins(const Vec3& x) const {
    return {length * length - (x.x() * x.x() + x.y() * x.y()), x.z() - z_min * cos_pitch,
            z_max * cos_pitch - x.z()};
  }

  // Velocity of a material point of the turning vanes (or disc) at lab position r: Omega z x r.
  Vec3 velocity_at(const Vec3& r) const { return Vec3(-omega * r.y(), omega * r.x(), 0.0); }
};

// The optional horizontal disc turning with the vanes (SPEC §1): the plane z = z_disc, touched
// from above, out to a radius.
struct Disc {
  bool enabled = false;
  double z = 0.0;       // m
  double radius = 0.0;  // m
  // Touching: centre above the plane within r, and inside the disc's radius.
  bool touches(const Vec3& x, double r) const {
    const double d = x.z() - z;
    return enabled && d >= 0.0 && d < r && x.x() * x.x() + x.y() * x.y() <= radius * radius;
  }
  // How far inside each condition of touches() the bead is (m, m^2; the first is the overlap).
  std::array<double, 2> touch_margins(const Vec3& x, double r) const {
    return {r - (x.z() - z), radius * radius - (x.x() * x.x() + x.y() * x.y())};
  }
};

}  // namespace vanedem
