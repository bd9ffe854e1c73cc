#pragma once
// The vane: a one-sided rectangle in the plane y' = 0 of the frame turning at Omega about +z
// (x' radial along the vane, y' normal on the side it pushes, z vertical), x' in [0, Lp],
// z in [z_min, z_max] (SPEC §1). Geometry only: the physics is in contact_law.hpp.
#include <cmath>

#include "vec3.hpp"

namespace vanedem {

struct Vane {
  double omega;   // rad/s
  double length;  // m
  double z_min, z_max;  // m

  // The frame at time t: radial unit vector and normal (the side it pushes).
  struct Frame {
    Vec3 radial, normal;
    double cos_t, sin_t;
    // lab -> vane-frame components
    Vec3 to_vane(const Vec3& v) const { return {v.dot(radial), v.dot(normal), v.z()}; }
    // vane-frame components -> lab
    Vec3 to_lab(const Vec3& v) const { return v.x() * radial + v.y() * normal + Vec3(0, 0, v.z()); }
  };
  Frame frame(double t) const {
    const double th = omega * t;
    const double c = std::cos(th), s = std::sin(th);
    return {Vec3(c, s, 0.0), Vec3(-s, c, 0.0), c, s};
  }

  // Is a bead of radius r centred at vane-frame position q in contact? Contact when the centre is
  // on the pushing side within r of the plane and its projection lies on the rectangle.
  bool touches(const Vec3& q, double r) const {
    return q.y() >= 0.0 && q.y() < r && q.x() >= 0.0 && q.x() <= length && q.z() >= z_min &&
           q.z() <= z_max;
  }
  // Has a bead at vane-frame position q left the vane for good (beyond its tip, below or above it)?
  bool beyond(const Vec3& q) const { return q.x() > length || q.z() < z_min || q.z() > z_max; }

  // Velocity of the vane's material point at lab position r: Omega z x r.
  Vec3 velocity_at(const Vec3& r) const { return Vec3(-omega * r.y(), omega * r.x(), 0.0); }
};

}  // namespace vanedem
