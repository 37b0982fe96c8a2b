// Work-precision table: relative depth error against time per case for the closed form, the
// project's ODE at rtol 1e-4 ... 1e-12, the plain Odeint dopri5 loop at the same tolerances and
// fixed-step classical RK4 at several step sizes, over the paper's fit (ScaledDrag{4.07, 1.66,
// 0.4}) at Fr 0.5, 1, 3, 10 (regime I for the first two, II for the others).
//
// The ODE errors are measured against depth_scaled(), itself held to 1e-12 relative (DESIGN.md)
// and checked here against an independent 50-digit root of the kinetic energy (cpp_bin_float_50,
// no Lambert W): the closed form's own error is that 50-digit comparison. Both columns are
// written for every row.
//
// Output: CSV, one row a method and setting, averaged over the four cases.

#include <boost/math/tools/roots.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/parameters.h"

#include "ode_runs.h"

namespace regolith_bench {

using regolith::model::ScaledDrag;


namespace {

using mp = boost::multiprecision::cpp_bin_float_50;

// z_stop / D from u = v^2 in 50 digits: in the linear branch
//   u(z) = Fr^2 e^{-x} + (1 - e^{-x}) / H - k (e^{-x} - 1 + x) / (2 H^2),  x = 2 H z, k = F / Z1,
// (no cancellation worth a digit at these H) with its root bracketed on [0, Z1]; past Z1 the
// constant-friction form z = Z1 + ln(1 + H u1 / (F - 1)) / (2 H).
double depth_reference(const ScaledDrag& d, double froude) {
  const mp F = d.F, H = d.H, Z1 = d.Z1, fr = froude;
  const mp k = F / Z1;
  auto u = [&](const mp& z) {
    const mp x = 2 * H * z;
    const mp e = exp(-x);
    return fr * fr * e + (1 - e) / H - k * (e - 1 + x) / (2 * H * H);
  };
  const mp u1 = u(Z1);
  if (u1 > 0) return static_cast<double>(Z1 + log(1 + H * u1 / (F - 1)) / (2 * H));
  boost::uintmax_t iters = 500;
  const auto r = boost::math::tools::toms748_solve(
      u, mp(0), Z1, u(mp(0)), u1, boost::math::tools::eps_tolerance<mp>(150), iters);
  return static_cast<double>((r.first + r.second) / 2);
}

struct Row {
  std::string method, setting;
  double steps = 0.0, time_us = 0.0, err_closed_mean = 0.0, err_closed_max = 0.0,
         err_ref_mean = 0.0, err_ref_max = 0.0;
};

// This thread's CPU time [s] (other processes on a shared machine do not count against it).
double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Median over 7 repetitions of the CPU time per case, each repetition running the four cases
// enough times to last >= 30 ms.
double time_per_case_us(const std::function<double(std::size_t)>& one, std::size_t n_cases) {
  volatile double sink = 0.0;
  long reps = 1;
  while (true) {
    const double t0 = thread_cpu_s();
    for (long r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < n_cases; ++i) sink = sink + one(i);
    if (thread_cpu_s() - t0 >= 0.03) break;
    reps *= 2;
  }
  std::vector<double> t;
  for (int k = 0; k < 7; ++k) {
    const double t0 = thread_cpu_s();
    for (long r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < n_cases; ++i) sink = sink + one(i);
    t.push_back((thread_cpu_s() - t0) / (reps * n_cases));
  }
  std::sort(t.begin(), t.end());
  return t[3] * 1e6;
}

}  // namespace

int write_work_precision(const std::string& path) {
  const ScaledDrag fit{4.07, 1.66, 0.4};
  const std::vector<double> frs{0.5, 1.0, 3.0, 10.0};
  std::vector<double> closed, reference;
  for (double fr : frs) {
    closed.push_back(regolith::model::depth_scaled(fit, fr));
    reference.push_back(depth_reference(fit, fr));
  }

  std::vector<Row> rows;
  auto add = [&](const std::string& method, const std::string& setting,
                 const std::function<RunResult(double)>& run) {
    Row row{method, setting};
    for (std::size_t i = 0; i < frs.size(); ++i) {
      const RunResult r = run(frs[i]);
      const double ec = std::fabs(r.z_stop - closed[i]) / closed[i];
      const double er = std::fabs(r.z_stop - reference[i]) / reference[i];
      row.steps += static_cast<double>(r.steps) / frs.size();
      row.err_closed_mean += ec / frs.size();
      row.err_ref_mean += er / frs.size();
      row.err_closed_max = std::max(row.err_closed_max, ec);
      row.err_ref_max = std::max(row.err_ref_max, er);
    }
    row.time_us = time_per_case_us([&](std::size_t i) { return run(frs[i]).z_stop; }, frs.size());
    rows.push_back(row);
    std::fprintf(stderr, "%-14s %-10s %9.3f us  err %.3g\n", method.c_str(), setting.c_str(),
                 row.time_us, row.err_closed_mean);
  };

  add("closed_form", "-", [&](double fr) {
    RunResult r;
    r.z_stop = regolith::model::depth_scaled(fit, fr);
    return r;
  });
  for (int e = 4; e <= 12; ++e) {
    const double rtol = std::pow(10.0, -e), atol = 1e-3 * rtol;
    char setting[32];
    std::snprintf(setting, sizeof setting, "rtol=1e-%d", e);
    add("ours_dopri5", setting, [&](double fr) { return run_ours(fit, fr, rtol, atol); });
  }
  for (int e = 4; e <= 12; ++e) {
    const double rtol = std::pow(10.0, -e), atol = 1e-3 * rtol;
    char setting[32];
    std::snprintf(setting, sizeof setting, "rtol=1e-%d", e);
    add("plain_dopri5", setting, [&](double fr) { return run_plain_dopri5(fit, fr, rtol, atol); });
  }
  for (int n : {8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096}) {
    char setting[32];
    std::snprintf(setting, sizeof setting, "dt=1/%d", n);
    add("rk4_fixed", setting, [&](double fr) { return run_rk4_fixed(fit, fr, 1.0 / n); });
  }

  std::FILE* f = std::fopen((path + ".tmp").c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s.tmp\n", path.c_str());
    return 1;
  }
  std::fprintf(f,
               "# Work-precision of the Eq. 12 depth, paper fit ScaledDrag{4.07,1.66,0.4}, Fr "
               "0.5 1 3 10 (mean and max over the four). err_closed: |z - depth_scaled| / "
               "depth_scaled; err_ref: against a 50-digit root (cpp_bin_float_50). ODE atol = "
               "1e-3 rtol; time: median thread CPU time per case, one core.\n");
  std::fprintf(f,
               "method,setting,steps_per_case,time_us_per_case,err_closed_mean,err_closed_max,"
               "err_ref_mean,err_ref_max\n");
  for (const Row& r : rows)
    std::fprintf(f, "%s,%s,%.1f,%.6g,%.3e,%.3e,%.3e,%.3e\n", r.method.c_str(), r.setting.c_str(),
                 r.steps, r.time_us, r.err_closed_mean, r.err_closed_max, r.err_ref_mean,
                 r.err_ref_max);
  const bool ok = std::fclose(f) == 0 && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
  if (!ok) std::fprintf(stderr, "cannot write %s\n", path.c_str());
  return ok ? 0 : 1;
}

}  // namespace regolith_bench
