# regolith.invert against the command line: the same inputs read by the same code and solved by
# the same front door, so the same intervals and flags to the last digit; a site; bad input named
# as a keyword.
import pytest

import regolith

PHOBOS = dict(mass=1.0, diameter=0.1, gravity=0.006, velocity=0.1)   # the paper's sphere

# Every method, both known properties, a speed sigma, a duration, an extrapolated Froude number.
CASES = [
    (dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="friction_angle", bulk_density=1400), {}),
    (dict(PHOBOS, velocity_sigma=0.005, depth=0.074, depth_sigma=0.005, duration=2.3,
          duration_sigma=0.1, solve_for="friction_angle", bulk_density=1400,
          bulk_density_sigma=100), {}),
    (dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="bulk_density", friction_angle=33,
          bulk_density_range=(600, 3000)), {}),
    (dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="friction_angle", bulk_density=1400),
     dict(method="lsq")),
    (dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="friction_angle", bulk_density=1400),
     dict(method="mcmc", seed=5)),
    (dict(mass=100, diameter=1, gravity=2e-4, velocity=1, depth=0.5, depth_sigma=0.05,
          solve_for="friction_angle", bulk_density=1400), {}),
]


def flags_of(kw, options):
    args = []
    for k, v in kw.items():
        flag = "--" + k.replace("_", "-")
        if isinstance(v, tuple):
            v = f"{v[0]!r}:{v[1]!r}"
        elif isinstance(v, str):
            v = v.replace("_", "-")
        args += [flag, v]
    for k, v in options.items():
        args += ["--" + k, v]
    return args


@pytest.mark.parametrize("kw,options", CASES)
def test_the_same_as_the_cli(cli_json, kw, options):
    want = cli_json("invert", *flags_of(kw, options))
    got = regolith.invert(**kw, **options)
    for key in ("median", "map", "method", "nuisance", "flags", "messages", "evaluations"):
        assert got[key] == want[key], key
    for key in ("ci68", "ci95", "prior"):
        assert list(got[key]) == want[key], key


def test_a_site_of_two_impacts_is_the_cli_batch_site(cli_json, tmp_path):
    rows = [dict(mass=1, diameter=0.1, velocity=0.1, depth=0.074, depth_sigma=0.005),
            dict(mass=1, diameter=0.1, velocity=0.2, depth=0.10, depth_sigma=0.005)]
    csv = tmp_path / "site.csv"
    csv.write_text("site,mass,diameter,velocity,depth,depth_sigma\n" +
                   "".join(f"a,{r['mass']},{r['diameter']},{r['velocity']},{r['depth']},"
                           f"{r['depth_sigma']}\n" for r in rows))
    want = cli_json("invert", "--batch", csv, "--gravity", "0.006", "--solve-for",
                    "friction-angle", "--bulk-density", "1400")[0]
    got = regolith.invert(gravity=0.006, solve_for="friction_angle", bulk_density=1400,
                          impacts=rows)
    assert got["median"] == want["median"]
    assert list(got["ci95"]) == want["ci95"]
    assert got["flags"] == want["flags"]
    assert got["evaluations"] == want["evaluations"]


def test_numpy_scalars_are_numbers():
    import numpy as np
    kw = dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="friction_angle",
              bulk_density=1400)
    plain = regolith.invert(**kw)
    numpy = regolith.invert(**dict(kw, mass=np.int64(1), depth=np.float64(0.074),
                                   depth_sigma=np.array(0.005)))
    assert numpy["median"] == plain["median"]


def test_the_curve_and_the_samples_are_arrays():
    kw = dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="friction_angle",
              bulk_density=1400)
    c = regolith.invert(**kw, curve_points=51)["curve"]
    assert c["x"].shape == (51,) and c["cdf"][-1] == pytest.approx(1.0, abs=1e-9)
    m = regolith.invert(**kw, method="mcmc", seed=2)
    assert m["samples"].ndim == 2 and m["samples"].shape[1] == len(m["sample_columns"])


@pytest.mark.parametrize("bad,words", [
    (dict(depth_sigma=0), "depth_sigma = 0 is out of range"),
    (dict(mass=1e308), "mass = 1e+308 is out of range"),
    (dict(frction_angle=30), "frction_angle= is not an input"),
    (dict(bulk_density_range=(1, 2, 3)), "bulk_density_range must be a pair"),
    (dict(depth=[0.07]), "depth must be a number"),
    (dict(depth=True), "depth must be a number, not bool"),
])
def test_bad_input_is_a_value_error_naming_the_keyword(bad, words):
    kw = dict(PHOBOS, depth=0.074, depth_sigma=0.005, solve_for="friction_angle", bulk_density=1400)
    kw.update(bad)
    with pytest.raises(ValueError, match=words.replace("+", r"\+")):
        regolith.invert(**kw)
    with pytest.raises(ValueError, match="method = newton is not accepted"):
        regolith.invert(**dict(PHOBOS, depth=0.074, depth_sigma=0.005,
                               solve_for="friction_angle", bulk_density=1400), method="newton")


def test_both_is_the_cli_and_the_same_on_any_number_of_threads(cli_json):
    kw = dict(PHOBOS, velocity=0.142512, depth=0.0384, depth_sigma=0.005, duration=0.9776,
              duration_sigma=0.0293, solve_for="both")
    want = cli_json("invert", *flags_of(kw, {}))
    one = regolith.invert(**kw, threads=1)
    two = regolith.invert(**kw, threads=2)
    for key in ("friction_angle_median", "bulk_density_median", "evaluations", "flags"):
        assert one[key] == want[key] == two[key], key
    assert list(one["bulk_density_ci95"]) == want["bulk_density_ci95"] == list(two["bulk_density_ci95"])
    with pytest.raises(ValueError, match="threads = -1 is out of range"):
        regolith.invert(**kw, threads=-1)
