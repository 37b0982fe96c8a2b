#!/usr/bin/env python3
"""regolith.predict on 1e6 cases against the C++ batch and against NumPy (docs/performance.md).

1. Every key: regolith.predict on NumPy arrays of 1e6 physical-path cases drawn like
   tools/batch-bench.sh's (m 0.1-100 kg, D 0.02-1 m, g 1e-5-10 m/s^2 log-uniform, Fr 0-15,
   phi 15-50 deg, rho_g 500-2500 kg/m^3), and `regolith predict --batch` on the same cases as
   CSV into /dev/null (parsing and formatting included: an upper bound of its compute time).
2. The depth alone, fit path (F = f'_o / m 1.2-10, H = h' / m 0.3-5, Z1 0.2-1, the same m, D,
   g, Fr): regolith.predict(outputs=("z_stop",)) against the closed forms (MODEL-NOTES "Closed
   forms": Lambert W0 in regime I, the logarithm of Eq. 4 in regime II) written with NumPy and
   scipy.special.lambertw, with the largest relative difference between the two.
Best of 3 wall-clock runs each, in one process; the depth alone best of 7 (a run is 10 ms),
and first.

    PYTHONPATH=build/python /usr/bin/python3 tools/python-bench.py [BUILD_DIR] [N]
"""
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.special import lambertw

import regolith

build = sys.argv[1] if len(sys.argv) > 1 else "build"
n = int(float(sys.argv[2])) if len(sys.argv) > 2 else 1_000_000
rng = np.random.default_rng(1)
m = 10 ** rng.uniform(-1, 2, n)
D = 10 ** rng.uniform(-1.7, 0, n)
g = 10 ** rng.uniform(-5, 1, n)
fr = rng.uniform(0, 15, n)
phi = rng.uniform(15, 50, n)
rho = rng.uniform(500, 2500, n)


def best(f, runs=3):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


import warnings
warnings.simplefilter("ignore")   # calibration warnings of the extrapolated cases
print(f"{n} cases, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")

F = rng.uniform(1.2, 10, n)
H = rng.uniform(0.3, 5, n)
Z1 = rng.uniform(0.2, 1, n)


def numpy_depth():
    """z_stop [m] by the closed forms in NumPy (scaled F, H, Z1, Fr; times D)."""
    k = F / Z1
    x1 = 2 * H * Z1
    e = np.exp(-x1)
    u1 = fr * fr * e + (1 - e) / H - k * (e - 1 + x1) / (2 * H * H)
    z = np.empty(n)
    two = u1 > 0   # regime II: passes Z1
    z[two] = Z1[two] + np.log1p(H[two] * u1[two] / (F[two] - 1)) / (2 * H[two])
    one = ~two
    b, kk, hh = 2 * H[one], k[one], H[one]
    q = 1 / kk + 1 / (2 * hh)
    p = (hh * fr[one] ** 2 - 1 - kk / (2 * hh)) / kk
    z[one] = q + lambertw(b * p * np.exp(-b * q), 0).real / b
    return z * D


f0, hp = F * m, H * m   # the module's inputs, made before either is timed as NumPy's F, H are
t_ours, ours = best(lambda: regolith.predict(mass=m, diameter=D, gravity=g, froude=fr,
                                             f0_prime=f0, h_prime=hp, z1_ratio=Z1,
                                             outputs=("z_stop",))["z_stop"], 7)
t_np, peer = best(numpy_depth, 7)
rel = np.max(np.abs(peer - ours) / ours)
print(f"depth alone: regolith.predict {t_ours * 1e3:.1f} ms, NumPy + scipy.special.lambertw "
      f"{t_np * 1e3:.1f} ms, ratio {t_np / t_ours:.1f}; largest relative difference {rel:.1e}")

# Every key last: its CSV (about 100 MB) is written back to disk while later runs would share
# the cores with the write-back.
t_py, _ = best(lambda: regolith.predict(mass=m, diameter=D, gravity=g, froude=fr,
                                        friction_angle=phi, bulk_density=rho))
with tempfile.TemporaryDirectory() as work:
    csv = os.path.join(work, "cases.csv")
    with open(csv, "w") as f:
        f.write("mass,diameter,gravity,froude,friction_angle,bulk_density\n")
        np.savetxt(f, np.column_stack([m, D, g, fr, phi, rho]), delimiter=",", fmt="%.17g")
    binary = os.path.join(build, "regolith")

    def cli():
        subprocess.run([binary, "predict", "--batch", csv, "--format", "csv"], check=True,
                       stdout=subprocess.DEVNULL)
    t_cli, _ = best(cli)
print(f"every key:  regolith.predict {t_py:.3f} s, regolith predict --batch (CSV to /dev/null) "
      f"{t_cli:.3f} s, ratio {t_py / t_cli:.2f}")
