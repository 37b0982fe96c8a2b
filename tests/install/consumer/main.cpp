// Predicts the depth of the paper's 1 kg, 10 cm sphere at Fr = 1 on glass beads (phi = 30 deg,
// rho_g = 1600 kg/m^3, Earth gravity), then inverts that depth for the friction angle with the
// bulk density known: the posterior must hold the angle that made the depth. Exit 0 when it does.
#include <cmath>
#include <cstdio>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/model/predict_inputs.h"

int main() {
  using namespace regolith;
  model::PredictInput in;
  in.mass = 1.0;
  in.diameter = 0.1;
  in.gravity = 9.81;
  in.froude = 1.0;
  in.friction_angle = 30.0;
  in.bulk_density = 1600.0;
  const model::Prediction p = model::predict_case(in, model::PredictSetup{}, model::FieldNamer{});

  inversion::Problem prob;
  prob.target = inversion::Target::friction_angle;
  prob.known.projectile.mass_kg = 1.0;
  prob.known.projectile.diameter_m = 0.1;
  prob.known.gravity_mps2 = 9.81;
  prob.known.froude = 1.0;
  prob.known.property = 1600.0;
  prob.obs.depth_m = p.z_stop_m;
  prob.obs.depth_sigma_m = 1e-3 * p.z_stop_m;   // 0.1 %: a tight posterior around the truth
  prob.prior = inversion::default_prior(prob.target);
  const inversion::Posterior post = inversion::grid_posterior(prob);

  std::printf("z_stop = %.6g m; friction angle: median %.4f deg, 95%% [%.4f, %.4f]\n", p.z_stop_m,
              post.median, post.ci95_lo, post.ci95_hi);
  // The noise-free depth lies at the posterior's centre, so the 95 % interval holds 30 deg.
  const bool ok = std::isfinite(p.z_stop_m) && post.ci95_lo < 30.0 && 30.0 < post.ci95_hi;
  return ok ? 0 : 1;
}
