#include "regolith/dem/simulation.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include <sched.h>

#include "pair_block.h"
#include "sphere_contact.h"
#include "worker_pool.h"

namespace regolith::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The cores this process may run on (its affinity mask: a batch scheduler's share, not the
// machine's count).
int available_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Tasks running or ready to run on the whole machine, this thread included; 0 when unknown.
int running_tasks() {
  std::ifstream in("/proc/stat");
  std::string key;
  long value = 0;
  while (in >> key) {
    if (key == "procs_running" && in >> value) return static_cast<int>(value);
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

}  // namespace

int default_threads() {
  // The fewest of five readings 10 ms apart: a task that runs for an instant (a shell starting
  // the next command) is not one that keeps a core busy, and one reading caught such tasks.
  int tasks = running_tasks();
  for (int i = 0; i < 4; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    tasks = std::min(tasks, running_tasks());
  }
  const int others = std::max(0, tasks - 1);
  return std::max(1, available_cores() - others);
}

void Beads::add(Vec3 p, double radius, Vec3 v, Vec3 w) {
  x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
  vx.push_back(v.x), vy.push_back(v.y), vz.push_back(v.z);
  wx.push_back(w.x), wy.push_back(w.y), wz.push_back(w.z);
  r.push_back(radius);
}

Simulation::Simulation(const ContactParameters& params, const Container& container, Beads beads,
                       std::optional<Body> projectile, const SimulationOptions& opt)
    : c_(container), b_(std::move(beads)), p_(std::move(projectile)), opt_(opt) {
  init(params);
  compute_forces();
}

Simulation::Simulation(const ContactParameters& params, const Container& container,
                       const SimulationState& state, const SimulationOptions& opt)
    : c_(container), opt_(opt) {
  init(params);
  load_state(state);
}

Simulation::Pool::Pool(int threads) : p(std::make_unique<WorkerPool>(threads)) {}
Simulation::Pool::Pool(const Pool& o) : p(o.p ? std::make_unique<WorkerPool>(o.p->threads()) : nullptr) {}
Simulation::Pool::Pool(Pool&&) noexcept = default;
Simulation::Pool& Simulation::Pool::operator=(const Pool& o) {
  if (this != &o) p = o.p ? std::make_unique<WorkerPool>(o.p->threads()) : nullptr;
  return *this;
}
Simulation::Pool& Simulation::Pool::operator=(Pool&&) noexcept = default;
Simulation::Pool::~Pool() = default;

std::vector<double>& Simulation::chunk_max() {
  chunk_max_.assign(static_cast<std::size_t>(pool_->chunks()), -kInf);
  return chunk_max_;
}

void Simulation::init(const ContactParameters& params) {
  if (auto e = params.check(); !e.empty()) throw std::invalid_argument(e);
  bb_ = pair_coefficients(params.bead, params.bead, params.bead_bead);
  bw_ = pair_coefficients(params.bead, params.wall, params.bead_wall);
  bp_ = pair_coefficients(params.bead, params.projectile, params.bead_projectile);
  pw_ = pair_coefficients(params.projectile, params.wall, params.bead_wall);
  bead_density_ = params.bead.density_kgpm3;
  if (opt_.threads <= 0) opt_.threads = default_threads();
  pool_ = Pool(opt_.threads);
}

void Simulation::set_projectile(std::optional<Body> p) {
  p_ = std::move(p);
  p_floor_hist_ = {}, p_wall_hist_ = {};
  pnbr_.clear();
  phist_.clear();
  std::fill(pslot_.begin(), pslot_.end(), -1);
  if (built_) rebuild_projectile_list();
  compute_forces();
}

namespace {

// Any bit set, -0.0 included: a spring of -0.0 and one of +0.0 may round differently later.
bool has_bits(const Vec3& v) {
  for (double x : {v.x, v.y, v.z})
    if (x != 0.0 || std::signbit(x)) return true;
  return false;
}

}  // namespace

SimulationState Simulation::export_state() const {
  const std::size_t n = b_.size();
  if (!built_ || n != synced_size_)
    throw std::logic_error("Simulation::export_state: the beads were edited since the last force pass; step first");
  SimulationState s;
  s.beads = b_;
  s.projectile = p_;
  s.time_s = t_;
  ContactState& c = s.contacts;
  c.steps = steps_;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k)
      if (has_bits(hist_[k].xi)) c.bead_bead.push_back({static_cast<std::uint32_t>(i), nbr_[k], hist_[k].xi});
  for (std::size_t i = 0; i < n; ++i) {
    if (has_bits(floor_hist_[i].xi)) c.bead_floor.push_back({static_cast<std::uint32_t>(i), floor_hist_[i].xi});
    if (has_bits(wall_hist_[i].xi)) c.bead_wall.push_back({static_cast<std::uint32_t>(i), wall_hist_[i].xi});
  }
  for (std::size_t q = 0; q < pnbr_.size(); ++q)
    if (has_bits(phist_[q].xi)) c.projectile_bead.push_back({pnbr_[q], phist_[q].xi});
  c.projectile_floor = p_floor_hist_.xi, c.projectile_wall = p_wall_hist_.xi;
  c.force.resize(n), c.torque.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.force[i] = {fx_[i], fy_[i], fz_[i]};
    c.torque[i] = {tx_[i], ty_[i], tz_[i]};
  }
  c.projectile_force = pf_, c.projectile_torque = pt_;
  return s;
}

void Simulation::restore_state(const SimulationState& s) {
  Simulation next(*this);   // a state that is refused leaves this run as it was
  next.load_state(s);
  *this = std::move(next);
}

void Simulation::load_state(const SimulationState& s) {
  const std::size_t n = s.beads.size();
  const Beads& q = s.beads;
  const ContactState& c = s.contacts;
  auto bad = [](const std::string& what) { throw std::invalid_argument("simulation state: " + what); };
  for (const auto* a : {&q.y, &q.z, &q.vx, &q.vy, &q.vz, &q.wx, &q.wy, &q.wz, &q.r})
    if (a->size() != n) bad("bead arrays of unequal length");
  if (c.force.size() != n || c.torque.size() != n)
    bad(std::to_string(c.force.size()) + " forces and " + std::to_string(c.torque.size()) + " torques for " +
        std::to_string(n) + " beads");
  if (!s.projectile && !c.projectile_bead.empty()) bad("projectile-bead springs without a projectile");
  b_ = q;
  p_ = s.projectile;
  t_ = s.time_s;
  steps_ = c.steps;
  // Fresh arrays and lists at the restored positions (no spring is carried from before); which
  // pairs a list holds beyond the touching ones does not change a sum (docs/dem.md "Engine").
  sync_bead_arrays();
  built_ = false;
  rebuild_bead_lists();
  drift2_max_ = -1.0;
  auto bead = [&](std::uint32_t i, const char* what) {
    if (i >= n) bad(std::string(what) + " spring on bead " + std::to_string(i) + " of " + std::to_string(n));
    return i;
  };
  for (const PairSpring& p : c.bead_bead) {
    bead(p.i, "bead-bead"), bead(p.j, "bead-bead");
    const auto row0 = nbr_.begin() + start_[p.i], row1 = nbr_.begin() + start_[p.i + 1];
    const auto it = std::lower_bound(row0, row1, p.j);   // rows are sorted by j
    if (it == row1 || *it != p.j)
      bad("bead pair (" + std::to_string(p.i) + ", " + std::to_string(p.j) + ") carries a spring but is not within contact range");
    hist_[static_cast<std::size_t>(it - nbr_.begin())].xi = p.xi;
  }
  for (const BeadSpring& w : c.bead_floor) floor_hist_[bead(w.i, "bead-floor")].xi = w.xi;
  for (const BeadSpring& w : c.bead_wall) wall_hist_[bead(w.i, "bead-wall")].xi = w.xi;
  for (const BeadSpring& w : c.projectile_bead) {
    const std::int32_t slot = pslot_[bead(w.i, "projectile-bead")];
    if (slot < 0) bad("projectile and bead " + std::to_string(w.i) + " carry a spring but are not within contact range");
    phist_[static_cast<std::size_t>(slot)].xi = w.xi;
  }
  p_floor_hist_.xi = c.projectile_floor, p_wall_hist_.xi = c.projectile_wall;
  for (std::size_t i = 0; i < n; ++i) {
    fx_[i] = c.force[i].x, fy_[i] = c.force[i].y, fz_[i] = c.force[i].z;
    tx_[i] = c.torque[i].x, ty_[i] = c.torque[i].y, tz_[i] = c.torque[i].z;
  }
  pf_ = p_ ? c.projectile_force : Vec3{}, pt_ = p_ ? c.projectile_torque : Vec3{};
}

void Simulation::sync_bead_arrays() {
  const std::size_t n = b_.size();
  m_.resize(n), inv_m_.resize(n), inv_i_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = b_.r[i];
    m_[i] = bead_density_ * (4.0 / 3.0) * kPi * r * r * r;
    inv_m_[i] = 1.0 / m_[i];
    inv_i_[i] = 1.0 / (0.4 * m_[i] * r * r);
  }
  fx_.assign(n, 0.0), fy_.assign(n, 0.0), fz_.assign(n, 0.0);
  tx_.assign(n, 0.0), ty_.assign(n, 0.0), tz_.assign(n, 0.0);
  floor_hist_.assign(n, {}), wall_hist_.assign(n, {});
  pslot_.assign(n, -1);
  start_.clear(), nbr_.clear(), hist_.clear();
  pnbr_.clear(), phist_.clear();
  synced_size_ = n;
}

void Simulation::rebuild_bead_lists() {
  const std::size_t n = b_.size();
  if (n != synced_size_ || m_.size() != n) sync_bead_arrays();
  const double skin = opt_.skin_m;
  r_max_ = 0.0;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < n; ++i) {
    r_max_ = std::max(r_max_, b_.r[i]);
    lo = {std::min(lo.x, b_.x[i]), std::min(lo.y, b_.y[i]), std::min(lo.z, b_.z[i])};
    hi = {std::max(hi.x, b_.x[i]), std::max(hi.y, b_.y[i]), std::max(hi.z, b_.z[i])};
  }
  if (n == 0) lo = hi = {};
  // Cells at least one interaction range wide; coarser when a stray bead would make the grid
  // much larger than the bead count.
  cell_ = 2.0 * r_max_ + skin;
  auto dims = [&](double c) {
    nx_ = static_cast<int>((hi.x - lo.x) / c) + 1;
    ny_ = static_cast<int>((hi.y - lo.y) / c) + 1;
    nz_ = static_cast<int>((hi.z - lo.z) / c) + 1;
    return static_cast<double>(nx_) * ny_ * nz_;
  };
  while (dims(cell_) > 4.0 * static_cast<double>(n) + 64.0) cell_ *= 1.26;
  lo_ = lo;
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  std::vector<std::uint32_t> cell_of(n);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(nx_ - 1, static_cast<int>((b_.x[i] - lo.x) / cell_));
    const int cy = std::min(ny_ - 1, static_cast<int>((b_.y[i] - lo.y) / cell_));
    const int cz = std::min(nz_ - 1, static_cast<int>((b_.z[i] - lo.z) / cell_));
    cell_of[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(cz) * ny_ + cy) * nx_ + cx);
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_beads_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_beads_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Verlet half list: two passes (count, fill), each row then sorted by j.
  std::vector<std::uint32_t> count(n + 1, 0);
  auto scan = [&](std::size_t i, auto&& emit) {
    const std::uint32_t ci = cell_of[i];
    const int cx = static_cast<int>(ci % nx_), cy = static_cast<int>((ci / nx_) % ny_),
              cz = static_cast<int>(ci / (static_cast<std::size_t>(nx_) * ny_));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) continue;
          const std::size_t c = (static_cast<std::size_t>(z) * ny_ + y) * nx_ + x;
          for (std::uint32_t q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
            const std::uint32_t j = cell_beads_[q];
            if (j <= i) continue;
            const double ddx = b_.x[i] - b_.x[j], ddy = b_.y[i] - b_.y[j], ddz = b_.z[i] - b_.z[j];
            const double cut = b_.r[i] + b_.r[j] + skin;
            if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) emit(j);
          }
        }
  };
  const std::size_t par_min = opt_.parallel_min_beads;
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t i = lo; i < hi; ++i) {
      std::uint32_t k = 0;
      scan(i, [&](std::uint32_t) { ++k; });
      count[i + 1] = k;
    }
  });
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) start[i + 1] = start[i] + count[i + 1];
  std::vector<std::uint32_t> nbr(start[n]);
  std::vector<ContactHistory> hist(start[n]);
  const bool have_old = start_.size() == n + 1;
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t i = lo; i < hi; ++i) {
      std::uint32_t k = start[i];
      scan(i, [&](std::uint32_t j) { nbr[k++] = j; });
      std::sort(nbr.begin() + start[i], nbr.begin() + start[i + 1]);
      if (!have_old) continue;
      // Carry each surviving contact's spring over (both rows sorted by j: a merge).
      std::uint32_t o = start_[i];
      for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
        while (o < start_[i + 1] && nbr_[o] < nbr[q]) ++o;
        if (o < start_[i + 1] && nbr_[o] == nbr[q]) hist[q] = hist_[o];
      }
    }
  });
  start_ = std::move(start);
  nbr_ = std::move(nbr);
  hist_ = std::move(hist);
  const std::size_t np = nbr_.size();
  pair_f_.assign(np, {}), pair_ti_.assign(np, {}), pair_tj_.assign(np, {});
  // Effective radius and mass of each listed pair, once a build: two divisions fewer a contact
  // and step in a kernel bound by its divider (square roots and divisions share one unit). And
  // each pair's i, for the kernel's lanes.
  pair_r_eff_.resize(np), pair_m_eff_.resize(np), pair_i_.resize(np);
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t i = lo; i < hi; ++i)
      for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
        const std::uint32_t j = nbr_[k];
        pair_i_[k] = static_cast<std::uint32_t>(i);
        pair_r_eff_[k] = b_.r[i] * b_.r[j] / (b_.r[i] + b_.r[j]);
        pair_m_eff_[k] = m_[i] * m_[j] / (m_[i] + m_[j]);
      }
  });

  // Reverse incidence, in ascending pair order.
  rstart_.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++rstart_[nbr_[k] + 1];
  for (std::size_t i = 0; i < n; ++i) rstart_[i + 1] += rstart_[i];
  rpair_.resize(np);
  {
    std::vector<std::uint32_t> fill(rstart_.begin(), rstart_.end() - 1);
    for (std::size_t k = 0; k < np; ++k) rpair_[fill[nbr_[k]]++] = static_cast<std::uint32_t>(k);
  }
  x0_ = b_.x, y0_ = b_.y, z0_ = b_.z;
  built_ = true;
  ++builds_;
  rebuild_projectile_list();
}

void Simulation::rebuild_projectile_list() {
  for (std::uint32_t j : pnbr_) pslot_[j] = -1;
  if (!p_ || b_.size() == 0) {
    pnbr_.clear(), phist_.clear();
    p_f_.clear(), p_tp_.clear(), p_tb_.clear();
    return;
  }
  const double skin = opt_.skin_m;
  const double cut_extra = 2.0 * skin;   // projectile skin: twice the beads'
  const double reach = p_->radius_m + r_max_ + cut_extra + 0.5 * skin;   // + drift since binning
  auto cell_range = [&](double c, double l, int nc, int& a, int& b) {
    a = std::max(0, static_cast<int>(std::floor((c - reach - l) / cell_)));
    b = std::min(nc - 1, static_cast<int>(std::floor((c + reach - l) / cell_)));
  };
  int x0, x1, y0, y1, z0, z1;
  cell_range(p_->pos.x, lo_.x, nx_, x0, x1);
  cell_range(p_->pos.y, lo_.y, ny_, y0, y1);
  cell_range(p_->pos.z, lo_.z, nz_, z0, z1);
  std::vector<std::uint32_t> cand;
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * ny_ + y) * nx_ + x;
        for (std::uint32_t q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
          const std::uint32_t j = cell_beads_[q];
          const double dx = p_->pos.x - b_.x[j], dy = p_->pos.y - b_.y[j], dz = p_->pos.z - b_.z[j];
          const double cut = p_->radius_m + b_.r[j] + cut_extra;
          if (dx * dx + dy * dy + dz * dz < cut * cut) cand.push_back(j);
        }
      }
  std::sort(cand.begin(), cand.end());
  std::vector<ContactHistory> hist(cand.size());
  std::size_t o = 0;
  for (std::size_t q = 0; q < cand.size(); ++q) {
    while (o < pnbr_.size() && pnbr_[o] < cand[q]) ++o;
    if (o < pnbr_.size() && pnbr_[o] == cand[q]) hist[q] = phist_[o];
  }
  pnbr_ = std::move(cand);
  phist_ = std::move(hist);
  for (std::size_t q = 0; q < pnbr_.size(); ++q) pslot_[pnbr_[q]] = static_cast<std::int32_t>(q);
  p_f_.assign(pnbr_.size(), {}), p_tp_.assign(pnbr_.size(), {}), p_tb_.assign(pnbr_.size(), {});
  p_build_pos_ = p_->pos;
}

void Simulation::compute_forces() {
  const std::size_t n = b_.size();
  const double dt = opt_.time_step_s;
  const double skin = opt_.skin_m;
  const std::size_t par_min = opt_.parallel_min_beads;
  if (!built_ || n != synced_size_) {
    rebuild_bead_lists();
  } else {
    double d2max = drift2_max_;   // from the drift loop of step(), when it ran
    if (d2max < 0.0) {
      std::vector<double>& d2max_part = chunk_max();
      pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int chunk) {
        double most = -kInf;
        for (std::size_t i = lo; i < hi; ++i) {
          const double dx = b_.x[i] - x0_[i], dy = b_.y[i] - y0_[i], dz = b_.z[i] - z0_[i];
          most = std::max(most, dx * dx + dy * dy + dz * dz);
        }
        d2max_part[static_cast<std::size_t>(chunk)] = most;
      });
      for (double part : d2max_part) d2max = std::max(d2max, part);
    }
    if (4.0 * d2max > skin * skin) {
      rebuild_bead_lists();
    } else if (p_ && norm(p_->pos - p_build_pos_) > skin) {
      rebuild_projectile_list();
    }
  }

  // Bead-bead pairs, by the contact kernel (pair_block.h): each touching pair gets the bits
  // sphere_contact gives it, each pair apart zeros.
  const PairKernelLaw law{(4.0 / 3.0) * bb_.e_eff_Pa, bb_.damping, bb_.friction, bb_.kt_over_kn,
                          bb_.tangential_damping, bb_.rolling_friction, dt};
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(ContactHistory) == sizeof(Vec3));
  const PairArrays arrays{b_.x.data(), b_.y.data(), b_.z.data(), b_.vx.data(), b_.vy.data(), b_.vz.data(),
                          b_.wx.data(), b_.wy.data(), b_.wz.data(), b_.r.data(), pair_i_.data(), nbr_.data(),
                          pair_r_eff_.data(), pair_m_eff_.data(), reinterpret_cast<double*>(hist_.data()),
                          reinterpret_cast<double*>(pair_f_.data()), reinterpret_cast<double*>(pair_ti_.data()),
                          reinterpret_cast<double*>(pair_tj_.data())};
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int) {
    pair_block(arrays, law, start_[lo], start_[hi]);
  });

  // Projectile-bead contacts (projectile is i, the bead j).
  const std::size_t npc = pnbr_.size();
  if (p_) {
    const Body& p = *p_;
    pool_->run(npc, npc > par_min, [&](std::size_t lo, std::size_t hi, int) {
      for (std::size_t q = lo; q < hi; ++q) {
        const std::uint32_t j = pnbr_[q];
        const Vec3 d = p.pos - Vec3{b_.x[j], b_.y[j], b_.z[j]};
        const double rs = p.radius_m + b_.r[j];
        const double d2 = dot(d, d);
        if (d2 >= rs * rs) {
          phist_[q] = {};
          p_f_[q] = {}, p_tp_[q] = {}, p_tb_[q] = {};
          continue;
        }
        const double rj = b_.r[j];
        const SphereContact sc = sphere_contact(bp_, d, std::sqrt(d2), p.radius_m, rj, p.radius_m * rj / rs,
                                                p.mass_kg * m_[j] / (p.mass_kg + m_[j]), p.vel,
                                                Vec3{b_.vx[j], b_.vy[j], b_.vz[j]}, p.omega,
                                                Vec3{b_.wx[j], b_.wy[j], b_.wz[j]}, phist_[q], dt);
        p_f_[q] = sc.force, p_tp_[q] = sc.torque_i, p_tb_[q] = sc.torque_j;
      }
    });
  }

  // Per-bead sums in a fixed order, with gravity and walls.
  const double g = opt_.gravity_mps2;
  const double rc = c_.radius_m;
  const bool floor = c_.floor;
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t i = lo; i < hi; ++i) {
      const double ri = b_.r[i];
      Vec3 f{0.0, 0.0, -m_[i] * g}, t{};
      for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
        f = f + pair_f_[k];
        t = t + pair_ti_[k];
      }
      for (std::uint32_t q = rstart_[i]; q < rstart_[i + 1]; ++q) {
        const std::uint32_t k = rpair_[q];
        f = f - pair_f_[k];
        t = t + pair_tj_[k];
      }
      if (pslot_[i] >= 0) {
        const std::size_t q = static_cast<std::size_t>(pslot_[i]);
        f = f - p_f_[q];
        t = t + p_tb_[q];
      }
      const Vec3 vi{b_.vx[i], b_.vy[i], b_.vz[i]}, wi{b_.wx[i], b_.wy[i], b_.wz[i]};
      auto wall = [&](Vec3 nrm, double delta, ContactHistory& h) {
        const double cri = ri - 0.5 * delta;
        const Vec3 v_rel = vi - cross(cri * wi, nrm);
        const ContactForce cf = hertz_mindlin_force(bw_, delta, ri, m_[i], nrm, v_rel, h, dt);
        f = f + cf.force;
        t = t + (-cri) * cross(nrm, cf.force - cf.normal * nrm) + rolling_torque(bw_, ri, cf.elastic, wi, nrm);
      };
      if (floor && b_.z[i] < ri) wall({0.0, 0.0, 1.0}, ri - b_.z[i], floor_hist_[i]);
      else floor_hist_[i] = {};
      const double rho = std::sqrt(b_.x[i] * b_.x[i] + b_.y[i] * b_.y[i]);
      if (rho + ri > rc && rho > 0.0) wall({-b_.x[i] / rho, -b_.y[i] / rho, 0.0}, rho + ri - rc, wall_hist_[i]);
      else wall_hist_[i] = {};
      fx_[i] = f.x, fy_[i] = f.y, fz_[i] = f.z;
      tx_[i] = t.x, ty_[i] = t.y, tz_[i] = t.z;
    }
  });

  if (p_) {
    Vec3 f{0.0, 0.0, -p_->mass_kg * g}, t{};
    for (std::size_t q = 0; q < npc; ++q) {
      f = f + p_f_[q];
      t = t + p_tp_[q];
    }
    projectile_wall_forces(f, t);
    pf_ = f, pt_ = t;
  } else {
    pf_ = {}, pt_ = {};
  }
}

// The projectile against the floor and the cylinder: the bead-wall pair law with the projectile's
// material. A sized scene keeps it a bead layer or more from both; a mis-sized one (a shallow bed,
// a narrow container) meets them, and the trace shows it, instead of the sphere passing through.
void Simulation::projectile_wall_forces(Vec3& f, Vec3& t) {
  Body& p = *p_;
  const double rp = p.radius_m;
  const double dt = opt_.time_step_s;
  auto wall = [&](Vec3 nrm, double delta, ContactHistory& h) {
    const double cr = rp - 0.5 * delta;
    const Vec3 v_rel = p.vel - cross(cr * p.omega, nrm);
    const ContactForce cf = hertz_mindlin_force(pw_, delta, rp, p.mass_kg, nrm, v_rel, h, dt);
    f = f + cf.force;
    t = t + (-cr) * cross(nrm, cf.force - cf.normal * nrm) + rolling_torque(pw_, rp, cf.elastic, p.omega, nrm);
  };
  if (c_.floor && p.pos.z < rp) wall({0.0, 0.0, 1.0}, rp - p.pos.z, p_floor_hist_);
  else p_floor_hist_ = {};
  const double rho = std::sqrt(p.pos.x * p.pos.x + p.pos.y * p.pos.y);
  if (rho + rp > c_.radius_m && rho > 0.0)
    wall({-p.pos.x / rho, -p.pos.y / rho, 0.0}, rho + rp - c_.radius_m, p_wall_hist_);
  else p_wall_hist_ = {};
}

void Simulation::step() {
  const std::size_t n = b_.size();
  const double dt = opt_.time_step_s, h = 0.5 * dt;
  const std::size_t par_min = opt_.parallel_min_beads;
  // Half kick and drift in one pass, which also finds the largest move since the last list
  // build (one parallel region fewer a step: on two cores each costs a thread wake-up).
  double d2max = 0.0;
  const bool lists_valid = built_ && n == synced_size_;
  std::vector<double>& d2max_part = chunk_max();
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int chunk) {
    double most = -kInf;
    for (std::size_t i = lo; i < hi; ++i) {
      b_.vx[i] += h * fx_[i] * inv_m_[i], b_.vy[i] += h * fy_[i] * inv_m_[i], b_.vz[i] += h * fz_[i] * inv_m_[i];
      b_.wx[i] += h * tx_[i] * inv_i_[i], b_.wy[i] += h * ty_[i] * inv_i_[i], b_.wz[i] += h * tz_[i] * inv_i_[i];
      b_.x[i] += dt * b_.vx[i], b_.y[i] += dt * b_.vy[i], b_.z[i] += dt * b_.vz[i];
      if (lists_valid) {
        const double dx = b_.x[i] - x0_[i], dy = b_.y[i] - y0_[i], dz = b_.z[i] - z0_[i];
        most = std::max(most, dx * dx + dy * dy + dz * dz);
      }
    }
    d2max_part[static_cast<std::size_t>(chunk)] = most;
  });
  for (double part : d2max_part) d2max = std::max(d2max, part);
  drift2_max_ = lists_valid ? d2max : -1.0;
  auto kick_projectile = [&]() {
    if (!p_) return;
    p_->vel = p_->vel + (h / p_->mass_kg) * pf_;
    p_->omega = p_->omega + (h / (0.4 * p_->mass_kg * p_->radius_m * p_->radius_m)) * pt_;
  };
  kick_projectile();
  if (p_) p_->pos = p_->pos + dt * p_->vel;
  t_ += dt;
  compute_forces();
  drift2_max_ = -1.0;
  pool_->run(n, n > par_min, [&](std::size_t lo, std::size_t hi, int) {
    for (std::size_t i = lo; i < hi; ++i) {
      b_.vx[i] += h * fx_[i] * inv_m_[i], b_.vy[i] += h * fy_[i] * inv_m_[i], b_.vz[i] += h * fz_[i] * inv_m_[i];
      b_.wx[i] += h * tx_[i] * inv_i_[i], b_.wy[i] += h * ty_[i] * inv_i_[i], b_.wz[i] += h * tz_[i] * inv_i_[i];
    }
  });
  kick_projectile();
  ++steps_;
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

double Simulation::bead_kinetic_energy_J() const {
  double e = 0.0;
  for (std::size_t i = 0; i < b_.size(); ++i) {
    e += 0.5 * m_[i] * (b_.vx[i] * b_.vx[i] + b_.vy[i] * b_.vy[i] + b_.vz[i] * b_.vz[i]);
    e += 0.5 / inv_i_[i] * (b_.wx[i] * b_.wx[i] + b_.wy[i] * b_.wy[i] + b_.wz[i] * b_.wz[i]);
  }
  return e;
}

double Simulation::max_bead_speed_mps() const {
  double v2 = 0.0;
  for (std::size_t i = 0; i < b_.size(); ++i)
    v2 = std::max(v2, b_.vx[i] * b_.vx[i] + b_.vy[i] * b_.vy[i] + b_.vz[i] * b_.vz[i]);
  return std::sqrt(v2);
}

std::size_t Simulation::bead_contacts() const {
  std::size_t c = 0;
  for (std::size_t k = 0; k < pair_f_.size(); ++k) c += dot(pair_f_[k], pair_f_[k]) > 0.0 ? 1 : 0;
  return c;
}

double Simulation::mean_overlap_ratio() const {
  double s = 0.0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < b_.size(); ++i)
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
      const std::uint32_t j = nbr_[k];
      const double dx = b_.x[i] - b_.x[j], dy = b_.y[i] - b_.y[j], dz = b_.z[i] - b_.z[j];
      const double rs = b_.r[i] + b_.r[j];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (d < rs) s += (rs - d) / rs, ++c;
    }
  return c ? s / static_cast<double>(c) : 0.0;
}

}  // namespace regolith::dem
