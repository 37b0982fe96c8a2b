// One sphere-sphere contact of the embedded DEM, composed from contact.h's law: shared by the
// engine (the projectile's contacts) and the contact kernel's test, which holds pair_block.h to
// its bits.
#pragma once

#include "regolith/dem/contact.h"

namespace regolith::dem {

// One sphere-sphere contact (bead-bead, or projectile-bead with the projectile as i): the force on
// i and the torques on i and j. d = x_i - x_j, dist = |d| < r_i + r_j. Lever arms go to the contact
// point, the middle of the overlap (as LIGGGHTS). Inline: it runs once a contact and step.
struct SphereContact {
  Vec3 force, torque_i, torque_j;
};
inline SphereContact sphere_contact(const PairCoefficients& pc, Vec3 d, double dist, double ri, double rj,
                                    double r_eff, double m_eff, Vec3 vi, Vec3 vj, Vec3 wi, Vec3 wj,
                                    ContactHistory& h, double dt) {
  const Vec3 nrm = (1.0 / dist) * d;
  const double delta = ri + rj - dist;
  const double cri = ri - 0.5 * delta, crj = rj - 0.5 * delta;
  const Vec3 v_rel = vi - vj - cross(cri * wi + crj * wj, nrm);
  const ContactForce cf = hertz_mindlin_force(pc, delta, r_eff, m_eff, nrm, v_rel, h, dt);
  const Vec3 c = cross(nrm, cf.force - cf.normal * nrm);
  const Vec3 roll = rolling_torque(pc, r_eff, cf.elastic, wi - wj, nrm);
  return {cf.force, (-cri) * c + roll, (-crj) * c - roll};
}

}  // namespace regolith::dem
