#!/usr/bin/python3
"""Cross-check of regolith's ensemble sampler against emcee (Foreman-Mackey et al. 2013) on the
same 1-D posterior: the friction angle from one penetration depth, the impact speed a Gaussian
nuisance sampled jointly (bench/inversion_cases.h: the paper's 1 kg, 10 cm sphere at 0.1 m/s
+/- 5 % on Phobos, g = 0.0057 m/s^2, bulk density 1400 kg/m^3, depth made at 25 deg, sigma 5 mm).

The forward model is reimplemented here from MODEL-NOTES ("Equation of motion", "Closed forms"):
f_o = alpha mu sqrt(rho_p rho_g) g A z_1, h = eta mu rho_g A, z_1 = z1' D; the regime I depth
z = q + W0(beta p exp(-beta q)) / beta (scipy.special.lambertw), the regime II depth
(m / 2h) ln[(h v^2 - m g + c (exp(2 h z_1 / m) - 1)) / (f_o - m g)], no arrest when f_o <= m g.

    /usr/bin/python3 bench/emcee_crosscheck.py [BUILD_DIR] [--steps N] [--seeds K]

Runs build/bench/regolith_mcmc_crosscheck (inputs, regolith's quantiles and timing, the grid's
quantiles as the exact reference), then emcee with the same walkers and steps, and prints a
table: each sampler's quantiles against the grid in units of its Monte Carlo error
sqrt(p (1 - p) / ESS) / density, and the wall-time ratio.
"""
import json
import math
import subprocess
import sys
import time

import emcee
import numpy as np
from scipy.special import lambertw


def depth_m(phi_deg, v, c):
    """Eq. 12 depth of arrest [m] (MODEL-NOTES closed forms); inf for no arrest."""
    m, d, g, rho_g = c["mass_kg"], c["diameter_m"], c["gravity_mps2"], c["bulk_density_kgpm3"]
    area = math.pi * d * d / 4.0
    rho_p = m / (math.pi * d ** 3 / 6.0)
    mu = math.tan(math.radians(phi_deg))
    z1 = c["z1_ratio"] * d
    f_o = c["alpha"] * mu * math.sqrt(rho_p * rho_g) * g * area * z1
    h = c["eta"] * mu * rho_g * area
    beta = 2.0 * h / m
    k = f_o / z1
    cc = m * k / (2.0 * h)
    P = h * v * v - m * g - cc
    Q = m * g + cc
    q, p = Q / k, P / k
    z = q + lambertw(beta * p * math.exp(-beta * q), 0).real / beta
    if z <= z1:
        return z
    if f_o <= m * g:
        return math.inf
    return (m / (2.0 * h)) * math.log((h * v * v - m * g + cc * math.expm1(2.0 * h * z1 / m))
                                      / (f_o - m * g))


def log_prob(theta, c):
    phi, u = theta
    lo, hi = c["prior_deg"]
    if not lo <= phi <= hi:
        return -math.inf
    v = c["velocity_mps"] + c["velocity_sigma_mps"] * u
    if v < 0.0:
        return -math.inf
    z = depth_m(phi, v, c)
    if not math.isfinite(z):
        return -math.inf
    r = (z - c["depth_m"]) / c["depth_sigma_m"]
    return -0.5 * (u * u + r * r)


def main():
    args = sys.argv[1:]
    build = "build"
    steps, seeds = 5000, 4
    i = 0
    while i < len(args):
        if args[i] == "--steps":
            steps = int(args[i + 1]); i += 2
        elif args[i] == "--seeds":
            seeds = int(args[i + 1]); i += 2
        else:
            build = args[i]; i += 1
    tool = f"{build}/bench/regolith_mcmc_crosscheck"
    levels = None
    rows = []
    for seed in range(1, seeds + 1):
        out = subprocess.run([tool, "--steps", str(steps), "--seed", str(seed)], check=True,
                             capture_output=True, text=True).stdout
        c = json.loads(out)
        levels = np.array(c["levels"])
        # The reimplemented forward model must give the depth regolith made at the truth.
        z_truth = depth_m(c["truth_deg"], c["velocity_mps"], c)
        assert abs(z_truth / c["depth_m"] - 1.0) < 1e-12, (z_truth, c["depth_m"])

        rng = np.random.default_rng(seed)
        nw = c["walkers"]
        p0 = np.column_stack([25.0 + 0.1 * rng.standard_normal(nw), 0.1 * rng.standard_normal(nw)])
        sampler = emcee.EnsembleSampler(nw, 2, log_prob, args=(c,),
                                        moves=emcee.moves.StretchMove(a=2.0))
        sampler.random_state = np.random.RandomState(seed).get_state()   # reproducible moves
        t0 = time.perf_counter()
        sampler.run_mcmc(p0, steps, progress=False)
        seconds = time.perf_counter() - t0
        chain = sampler.get_chain()
        tau_all = emcee.autocorr.integrated_time(chain[steps // 2:], c=5, quiet=True)
        burn = min(steps // 2, int(math.ceil(5 * max(tau_all))))
        kept = chain[burn:]
        tau = emcee.autocorr.integrated_time(kept, c=5, quiet=True)
        flat = kept[:, :, 0].ravel()
        ess = flat.size / tau[0]
        q_emcee = np.percentile(flat, 100 * levels)
        rows.append(dict(seed=seed, c=c, q_emcee=q_emcee, ess_emcee=ess, tau_emcee=tau[0],
                         seconds_emcee=seconds, acc_emcee=float(np.mean(sampler.acceptance_fraction))))

    grid = np.array(rows[0]["c"]["grid_quantiles_deg"])
    dens = np.array(rows[0]["c"]["grid_density_at_quantiles"])
    se_unit = np.sqrt(levels * (1 - levels)) / dens   # times 1 / sqrt(ESS)
    print(f"posterior: friction angle, depth {rows[0]['c']['depth_m']:.6f} +/- "
          f"{rows[0]['c']['depth_sigma_m']} m, speed 0.1 +/- 5 % m/s; {rows[0]['c']['walkers']} "
          f"walkers x {steps} steps, {seeds} seeds")
    print("grid quantiles [deg]: " + " ".join(f"{x:.4f}" for x in grid))
    print("| seed | sampler | q2.5 | q15.9 | q50 | q84.1 | q97.5 | max abs z | tau [steps] | ESS | "
          "acceptance | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    zmax = {"regolith": [], "emcee": []}
    tr, te = [], []
    for r in rows:
        c = r["c"]
        for name, q, ess, tau, acc, sec in (
                ("regolith", np.array(c["mcmc_quantiles_deg"]), c["mcmc_ess"], c["mcmc_tau_steps"],
                 c["mcmc_acceptance"], c["mcmc_seconds"]),
                ("emcee", r["q_emcee"], r["ess_emcee"], r["tau_emcee"], r["acc_emcee"],
                 r["seconds_emcee"])):
            z = (q - grid) / (se_unit / math.sqrt(ess))
            zmax[name].append(np.max(np.abs(z)))
            print(f"| {r['seed']} | {name} | " + " | ".join(f"{x:.4f}" for x in q) +
                  f" | {np.max(np.abs(z)):.2f} | {tau:.1f} | {ess:.0f} | {acc:.3f} | {sec:.3f} |")
        tr.append(c["mcmc_seconds"]); te.append(r["seconds_emcee"])
    ratio = np.median(te) / np.median(tr)
    print(f"median wall time: regolith {np.median(tr):.3f} s, emcee {np.median(te):.3f} s "
          f"(emcee / regolith = {ratio:.0f}); same walkers, steps, stretch a = 2")
    ok = max(zmax["regolith"] + zmax["emcee"]) < 4.0
    print("quantiles within 4 Monte Carlo errors of the grid for both samplers:",
          "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
