// What the LIGGGHTS bridge's tests share: a fresh scratch folder, and a small bed for the deck
// writer (no simulation needed).
#pragma once

#include <filesystem>
#include <string>

#include "regolith/dem/bed.h"
#include "regolith/dem/scene.h"

namespace regolith::dem::test {

// An empty folder under the temporary directory, named for the test.
inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("regolith_liggghts_test_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// A bed of a few beads on a square grid.
inline Bed grid_bed() {
  Bed bed;
  bed.scene = small_scene();
  bed.gravity_mps2 = 9.81;
  const double d = bed.scene.bead_diameter_m;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) bed.beads.add({i * d, j * d, 0.5 * d}, 0.5 * d);
  bed.measures = measure_bed(bed.scene, bed.beads);
  return bed;
}

}  // namespace regolith::dem::test
