// LIGGGHTS input decks for the embedded DEM's scenes (docs/dem.md "LIGGGHTS bridge"): the same
// scene, contact law and parameters (dem::Scene, dem::ContactParameters), written for Debian's
// LIGGGHTS 3.8 so that a scene too large for one machine runs on an MPI cluster, and so that the
// embedded engine can be checked against a trusted one.
//
// Particle types: 1 beads, 2 the projectile, 3 the walls (cylinder and floor). The walls act on
// the beads only, as in the embedded engine (the projectile never reaches them in a sized scene).
#pragma once

#include <cstdint>
#include <string>

#include "regolith/dem/bed.h"
#include "regolith/dem/impact.h"
#include "regolith/dem/scene.h"

namespace regolith::dem {

// What LIGGGHTS must be given for one pair law (see liggghts_deck.cpp for each conversion).
struct LiggghtsPairInput {
  // `model hertz` maps its coefficientRestitution to damping with the linear-spring relation, so
  // the value that reproduces the embedded damping (and hence the set restitution) is written.
  double restitution = 0.0;
  double friction = 0.0;
  // `rolling_friction cdt`: torque mu_r R* k_n delta, R* the effective radius. The embedded law
  // already uses R* as lever arm, so its coefficient carries over 1:1.
  double rolling_friction = 0.0;
};
LiggghtsPairInput liggghts_pair_input(const PairLaw& law);
// A rolling coefficient given for each body's own radius as lever arm (Chrono's convention), as
// LIGGGHTS cdt wants it for the pair (radii r_i, r_j; a wall: r_j = inf): mu_own r_i / R*.
double cdt_from_own_radius(double mu_own, double r_i_m, double r_j_m);

// Smallest prime above n: LIGGGHTS's random generators want primes above 10000.
std::uint64_t prime_above(std::uint64_t n);
bool is_prime(std::uint64_t n);
// The deck's seeds from a regolith seed: distinct primes above 10000.
std::uint64_t liggghts_seed(std::uint64_t seed, int which);

// Files a run reads and writes, relative to its directory.
struct DeckFiles {
  std::string bed_data = "bed.data";          // impact from an exported bed (read_data)
  std::string bed_dump = "bed.dump";          // prepare: final bead positions (id type x y z radius)
  std::string restart_out = "bed.restart";    // prepare: the settled bed, to continue it in LIGGGHTS
  std::string trajectory = "trajectory.txt";  // impact: t z v a of the projectile
};

// Everything before the particles: units, styles, `processors * * 1`, `newton off`, `communicate
// single vel yes`, the box (source_cmd empty) or source_cmd (read_data FILE, or read_restart FILE
// for a deck that continues a bed; then newton and communicate are set again after it, as LIGGGHTS
// 3.8 does not restore them), neighbour binning, materials, contact law and time step.
std::string liggghts_header(const Scene& s, double box_top_m, double time_step_s, const std::string& source_cmd);

// Bed preparation: insertion (fix insert/pack, the 1 +/- spread bead sizes as five equally
// numerous classes), settling at settle_gravity until the mean bead kinetic energy (translation
// and rotation) is below kinetic_threshold m g d, then relaxation to the target gravity in stages
// of at most stage_factor, each to relax_kinetic_threshold at its own gravity; max_settle_time_s
// caps each stage. Writes the bed dump and a restart.
std::string prepare_deck(const Scene& s, const PrepareOptions& opt, const DeckFiles& files = {});

// The bed as a LIGGGHTS data file (atom_style granular: id type diameter density x y z), with the
// projectile as atom N + 1 of type 2 placed at first contact.
std::string bed_data_file(const Bed& bed, const ImpactSetup& setup);

// The impact, from files.bed_data (the bed and the projectile; LIGGGHTS 3.8 cannot add an atom
// after read_restart, so an impact never starts from a restart). The trajectory file gets one row per sample: t [s], z [m] below first
// contact, v [m/s] and a = -F_z / m [m/s^2] downward (F_z the total force, gravity included, as
// fcm() gives it). The run ends at the first check (every 10 samples) with v* < vstar_stop, or at
// the time cap.
std::string impact_deck(const Bed& bed, const ImpactSetup& setup, const DeckFiles& files = {});

}  // namespace regolith::dem
