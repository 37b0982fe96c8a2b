// The DEM engine: beads in structure-of-arrays form, one projectile kept out of the bead grid, a
// cylindrical container wall and a flat floor, velocity-Verlet time stepping.
//
// Neighbours: a cell list rebuilt into a Verlet half list (pairs i < j within r_i + r_j + skin)
// whenever a bead has moved more than skin / 2 since the last build. The projectile, ten bead
// diameters wide, is not binned: its candidate beads come from a direct scan of the cells its
// sphere (plus a larger skin) overlaps, redone when it has moved more than one bead skin.
//
// Determinism: every pair force is computed on its own (threads over pairs) into a pair array,
// then each bead sums its pairs in a fixed order (threads over beads, no atomics), so a run is
// bitwise the same for the same input whatever the thread count.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "regolith/dem/contact.h"

namespace regolith::dem {

class WorkerPool;

struct Beads {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz;   // [m], [m/s], [rad/s]
  std::vector<double> r;                                 // radius [m]
  std::size_t size() const { return x.size(); }
  void add(Vec3 pos, double radius, Vec3 vel = {}, Vec3 omega = {});
};

struct Body {          // the projectile
  Vec3 pos, vel, omega;
  double radius_m = 0.0;
  double mass_kg = 0.0;
};

struct Container {
  double radius_m = std::numeric_limits<double>::infinity();   // cylinder about the z axis
  bool floor = true;                                           // plane z = 0, beads above
};

// Everything a run's next steps depend on beyond the options and the scene's parameters: the
// bodies, the clock, every contact's tangential spring and the forces of the last force pass
// (step() kicks with them before it computes new ones; recomputing them would advance every spring
// a second time, and the damping terms were evaluated at the half-step velocities). Springs are
// keyed by bead indices, not by neighbour-list slots, so the state does not depend on when the
// lists were last built; only springs with any bit set are listed (an absent one is zero).
struct PairSpring {   // bead-bead contact, i < j
  std::uint32_t i = 0, j = 0;
  Vec3 xi;            // [m]
};
struct BeadSpring {   // a bead's contact with the floor, the wall or the projectile
  std::uint32_t i = 0;
  Vec3 xi;            // [m]
};
struct ContactState {
  std::int64_t steps = 0;
  std::vector<PairSpring> bead_bead;                              // ascending (i, j)
  std::vector<BeadSpring> bead_floor, bead_wall, projectile_bead;  // ascending i
  Vec3 projectile_floor, projectile_wall;                          // the projectile's wall springs
  std::vector<Vec3> force, torque;     // per bead, the last force pass, gravity included [N], [N m]
  Vec3 projectile_force, projectile_torque;
};
struct SimulationState {
  Beads beads;
  std::optional<Body> projectile;
  double time_s = 0.0;
  ContactState contacts;
};

struct SimulationOptions {
  double gravity_mps2 = 9.81;      // along -z
  double time_step_s = 1e-5;
  double skin_m = 1e-3;            // Verlet skin of the bead lists
  int threads = 0;                 // worker threads, the caller's included; 0: default_threads()
  // Below a few thousand beads a parallel region costs more than it saves (on a shared 2-core
  // machine a barrier can wait for a descheduled thread): smaller loops run on one thread.
  std::size_t parallel_min_beads = 2000;
};

// What threads = 0 stands for: the cores this process may use (its affinity mask) less the other
// tasks running on the machine when it is asked (/proc/stat's procs_running, the fewest of five
// readings over 40 ms, so that a task of an instant does not count), at least one.
// Beside a busy process, two threads of a loop that waits for both at every step ran no faster
// than one (docs/dem.md, "Threads and a shared machine").
int default_threads();

class Simulation {
 public:
  Simulation(const ContactParameters& params, const Container& container, Beads beads,
             std::optional<Body> projectile, const SimulationOptions& opt);
  // A run continued from an exported state: no force pass at construction, the next step() is
  // the one the exporting run would have taken (bitwise, with the same options).
  Simulation(const ContactParameters& params, const Container& container, const SimulationState& state,
             const SimulationOptions& opt);

  // The state after the last step (or construction). Throws std::logic_error after
  // mutable_beads() until the next step, when the forces no longer match the positions.
  SimulationState export_state() const;
  // Replaces bodies, clock, springs and forces, and rebuilds the neighbour lists at the restored
  // positions. Throws std::invalid_argument on a state that cannot be a run's: array sizes that
  // differ from the bead count, an index out of range, a spring on a pair out of contact range;
  // the run is then left as it was. bead_contacts() counts from the next force pass on.
  void restore_state(const SimulationState& state);

  void step();                         // one velocity-Verlet step
  void run(std::int64_t steps);

  const Beads& beads() const { return b_; }
  Beads& mutable_beads() { invalidate(); return b_; }   // for bed preparation (edits positions)
  const std::optional<Body>& projectile() const { return p_; }
  void set_projectile(std::optional<Body> p);
  void set_gravity(double g) { opt_.gravity_mps2 = g; }
  const SimulationOptions& options() const { return opt_; }
  void set_time_step(double dt) { opt_.time_step_s = dt; }

  double time_s() const { return t_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t list_builds() const { return builds_; }
  Vec3 projectile_force() const { return pf_; }          // total, gravity included [N]
  double bead_kinetic_energy_J() const;                  // translation + rotation
  double max_bead_speed_mps() const;
  std::size_t bead_contacts() const;                     // touching bead-bead pairs
  double mean_overlap_ratio() const;                     // mean delta / (r_i + r_j), touching pairs
  double bead_mass(std::size_t i) const { return m_[i]; }
  // Force on bead i at the last step [N] (gravity included).
  Vec3 bead_force(std::size_t i) const { return {fx_[i], fy_[i], fz_[i]}; }

 private:
  void init(const ContactParameters& params);
  void load_state(const SimulationState& state);
  void invalidate() { built_ = false; }
  void sync_bead_arrays();
  void rebuild_bead_lists();
  void rebuild_projectile_list();
  void compute_forces();

  void projectile_wall_forces(Vec3& f, Vec3& t);

  PairCoefficients bb_, bw_, bp_, pw_;
  Container c_;
  Beads b_;
  std::optional<Body> p_;
  SimulationOptions opt_;
  // The threads of the parallel loops (src/dem/worker_pool.h); a copy starts threads of its own.
  struct Pool {
    std::unique_ptr<WorkerPool> p;
    Pool() = default;
    explicit Pool(int threads);
    Pool(const Pool& o);
    Pool(Pool&&) noexcept;
    Pool& operator=(const Pool& o);
    Pool& operator=(Pool&&) noexcept;
    ~Pool();
    WorkerPool* operator->() const { return p.get(); }
  } pool_;
  // One slot a chunk for a loop's largest drift, kept between steps (no allocation a step).
  std::vector<double> chunk_max_;
  std::vector<double>& chunk_max();
  double t_ = 0.0;
  std::int64_t steps_ = 0, builds_ = 0;
  bool built_ = false;

  std::vector<double> m_, inv_m_, inv_i_;              // per bead
  std::vector<double> fx_, fy_, fz_, tx_, ty_, tz_;    // per bead, last step
  // Verlet half list in CSR form: pairs k in [start_[i], start_[i+1]) are (i, nbr_[k]), j > i.
  std::vector<std::uint32_t> start_, nbr_;
  std::vector<ContactHistory> hist_;
  // Per pair results of the last force pass: force on i, torques on i and on j.
  std::vector<Vec3> pair_f_, pair_ti_, pair_tj_;
  std::vector<double> pair_r_eff_, pair_m_eff_;         // per listed pair, from the last build
  std::vector<std::uint32_t> pair_i_;                   // i of each listed pair (the contact kernel's)
  // Reverse incidence: pairs where a bead is the j, in ascending pair order.
  std::vector<std::uint32_t> rstart_, rpair_;
  std::vector<double> x0_, y0_, z0_;                   // positions at the last build
  double drift2_max_ = -1.0;   // largest squared move since the build, from step()'s drift; < 0: unknown
  // Cell grid of the last build (beads only).
  double cell_ = 0.0;
  Vec3 lo_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_beads_;
  // Wall contact histories per bead.
  std::vector<ContactHistory> floor_hist_, wall_hist_;
  // Projectile list: candidate beads (ascending), histories, per-contact results.
  std::vector<std::uint32_t> pnbr_;
  std::vector<ContactHistory> phist_;
  std::vector<Vec3> p_f_, p_tp_, p_tb_;                // force on the projectile, torques on it and the bead
  ContactHistory p_floor_hist_, p_wall_hist_;          // projectile-wall springs
  std::vector<std::int32_t> pslot_;                    // per bead: index in pnbr_ or -1
  Vec3 p_build_pos_;
  Vec3 pf_, pt_;                                       // projectile force and torque
  double r_max_ = 0.0;
  double bead_density_ = 0.0;
  std::size_t synced_size_ = static_cast<std::size_t>(-1);
};

}  // namespace regolith::dem
