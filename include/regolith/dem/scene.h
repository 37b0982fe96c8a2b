// A DEM validation scene: container, bed, projectile and contact parameters, and its sizing from
// the impact's predicted Froude regime (paper Sect. 3.3; DESIGN.md "Model no more than a scene
// needs"): container about 3 D in regime I, at least 4.5 D in regime II; bed depth from the
// predicted z_stop plus a margin.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "regolith/dem/contact.h"

namespace regolith::dem {

struct Scene {
  std::string name = "small";
  double bead_diameter_m = 0.01;         // mean
  double bead_size_spread = 0.05;        // diameters uniform in mean (1 +/- spread)
  double container_diameter_m = 0.12;
  double bed_depth_m = 0.06;             // fill height of the settled bed (target)
  double projectile_diameter_m = 0.04;
  double projectile_mass_kg = 0.064;
  double steps_per_contact = 50.0;       // dt = (bead-bead contact time at 1 m/s) / this
  double skin_ratio = 0.1;               // Verlet skin / bead diameter
  double packing_fraction_guess = 0.6;   // for the bead count before settling
  ContactParameters contact;

  std::string check() const;             // empty when valid, else names the field
  std::size_t bead_count() const;        // beads the preparation inserts
};

// Every number of a scene by a stable name (bed files, LIGGGHTS decks, docs).
std::vector<std::pair<std::string, double*>> scene_fields(Scene& s);

// The paper's scene (Sect. 2.4): 45 cm container, 22 cm fill, 1 kg 10 cm sphere.
Scene paper_scene();
// A scene small enough for a test: 4 cm sphere of the paper's projectile density, 12 cm container,
// 6 cm fill (about 1,000 beads).
Scene small_scene();

// What the forward model predicts for the scene's impact, and the sizes it implies.
struct SceneSizing {
  std::string regime;            // "I", "II", "no_arrest"
  double z_stop_pred_m = 0.0;
  double t_stop_pred_s = 0.0;
  double container_diameter_m = 0.0;
  double bed_depth_m = 0.0;
  std::string method;            // how the prediction was made
};
// Sizes for impacts up to Froude number fr_max at gravity g of the scene's projectile, on glass
// beads described by friction angle 22 deg and bulk density packing x bead density (docs/dem.md).
SceneSizing size_scene(const Scene& base, double gravity_mps2, double fr_max);

// Time step for a scene: the shortest bead-bead, bead-wall and bead-projectile contact time at
// relative speed max(1 m/s, speed) over steps_per_contact, rounded down so that a whole number of
// steps fills 1 / sample_rate_hz.
double time_step_s(const Scene& s, double speed_mps, double sample_rate_hz = 1e4);

// Rough resource figures printed before a run.
std::size_t memory_estimate_bytes(std::size_t beads);
double run_time_estimate_s(double particle_steps, int threads);   // at the measured throughput

}  // namespace regolith::dem
