# regolith.predict against the command line (the same code, so the same bits), NumPy
# broadcasting, the depth-only path, and bad input named as a keyword.
import math

import numpy as np
import pytest

import regolith

SPHERE = dict(mass=1.0, diameter=0.1, gravity=9.81)   # the paper's 1 kg, 10 cm sphere

# Cases over both paths, both speed inputs, the area input, both regimes and no arrest.
CASES = [
    dict(SPHERE, froude=1.0, friction_angle=30.0, bulk_density=1600.0),
    dict(SPHERE, velocity=0.3, friction_angle=25.0, bulk_density=1500.0),
    dict(SPHERE, froude=8.0, friction_angle=40.0, bulk_density=1700.0, alpha=15.0, eta=3.0),
    dict(SPHERE, froude=0.0, friction_angle=35.0, bulk_density=1600.0),
    dict(mass=9.8, area=0.08, gravity=1.4e-4, velocity=0.12, friction_angle=35.0,
         bulk_density=1190.0, projectile_density=600.0),
    dict(SPHERE, froude=2.0, f0_prime=6.2, h_prime=2.7, z1_ratio=0.4),
    dict(SPHERE, froude=2.0, f0_prime=0.9, h_prime=2.7, z1_ratio=0.4),   # f'_o < m: no arrest
    dict(mass=100.0, diameter=0.3, gravity=0.0059, froude=30.0, friction_angle=38.0,
         bulk_density=1200.0),
]
COLUMNS = ["mass", "diameter", "area", "gravity", "velocity", "froude", "friction_angle",
           "bulk_density", "alpha", "eta", "z1_ratio", "f0_prime", "h_prime",
           "projectile_density"]
NUMBER_KEYS = ["froude", "z_stop", "t_stop", "t_stop_vstar", "z_stop_over_d", "t_stop_scaled",
               "a_peak", "z_h", "d_eff", "rho_p"]
OPTIONAL_KEYS = ["fr_transition", "f_o", "h", "z_1"]
STRING_KEYS = ["regime", "method", "law", "path", "d_eff_source", "rho_p_source"]


def scalar(x):
    return float(np.asarray(x))


def test_bitwise_identical_to_the_cli_batch(cli_json, tmp_path):
    csv = tmp_path / "cases.csv"
    csv.write_text(",".join(COLUMNS) + "\n" + "".join(
        ",".join(repr(c[k]) if k in c else "" for k in COLUMNS) + "\n" for c in CASES))
    rows = cli_json("predict", "--batch", csv)
    assert len(rows) == len(CASES)
    for case, row in zip(CASES, rows):
        with _quiet():
            r = regolith.predict(**case)
        for k in NUMBER_KEYS:
            expected = math.inf if row[k] is None else row[k]   # JSON null: unbounded
            assert scalar(r[k]) == expected, (case, k)            # exact: the same code
        for k in OPTIONAL_KEYS:
            if row[k] is None:
                assert np.ma.is_masked(r[k]), (case, k)
            else:
                assert float(r[k]) == row[k], (case, k)
        for k in STRING_KEYS:
            assert str(r[k]) == row[k], (case, k)


class _quiet:
    """Calibration warnings (Fr > 10, ...) are expected for some cases and irrelevant here."""

    def __enter__(self):
        import warnings
        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("ignore")

    def __exit__(self, *exc):
        return self._w.__exit__(*exc)


def test_broadcasting_matches_element_calls():
    fr = np.array([0.5, 1.0, 2.0, 4.0])
    phi = np.array([[20.0], [30.0], [40.0]])
    r = regolith.predict(**SPHERE, froude=fr, friction_angle=phi, bulk_density=1600.0)
    assert r["z_stop"].shape == (3, 4)
    for i in range(3):
        for j in range(4):
            one = regolith.predict(**SPHERE, froude=fr[j], friction_angle=phi[i, 0],
                                   bulk_density=1600.0)
            assert scalar(one["z_stop"]) == r["z_stop"][i, j]
            assert scalar(one["t_stop"]) == r["t_stop"][i, j]
            assert str(one["regime"]) == r["regime"][i, j]


def test_results_do_not_depend_on_the_threads():
    # 50 000 elements run in several chunks, each slice of 7 in one: the same bits either way.
    fr = np.linspace(0.0, 20.0, 50_000)
    whole = regolith.predict(**SPHERE, froude=fr, friction_angle=33.0, bulk_density=1600.0)
    for start in (0, 12_345, 49_993):
        part = regolith.predict(**SPHERE, froude=fr[start:start + 7], friction_angle=33.0,
                                bulk_density=1600.0)
        for k in ("z_stop", "t_stop", "a_peak"):
            assert np.array_equal(part[k], whole[k][start:start + 7])


def test_depth_alone_is_the_same_double():
    fr = np.linspace(0.0, 30.0, 1001)
    phi = np.linspace(10.0, 60.0, 1001)
    full = regolith.predict(**SPHERE, froude=fr, friction_angle=phi, bulk_density=1600.0)
    depth = regolith.predict(**SPHERE, froude=fr, friction_angle=phi, bulk_density=1600.0,
                             outputs=("z_stop",))
    assert list(depth) == ["z_stop"]
    assert np.array_equal(depth["z_stop"], full["z_stop"])


def fit_cases(n, seed):
    rng = np.random.default_rng(seed)
    m = 10 ** rng.uniform(-1, 2, n)
    fr = rng.uniform(0, 15, n)
    fr[::10] = 0.0
    return dict(mass=m, diameter=10 ** rng.uniform(-1.7, 0, n), gravity=10 ** rng.uniform(-5, 1, n),
                froude=fr, f0_prime=m * rng.uniform(0.8, 10, n), h_prime=m * rng.uniform(0.3, 5, n),
                z1_ratio=rng.uniform(0.2, 1, n))


@pytest.mark.parametrize("speed", ["froude", "velocity"])
def test_fit_path_depth_alone_by_columns_is_the_cli_s(cli_json, tmp_path, speed):
    # outputs=("z_stop",) on exactly the fit path's inputs takes whole columns (the depth by vector
    # lanes, model::depth_fit_columns): still the CLI's doubles, case by case, in both regimes and
    # no arrest, over more than one block and chunk of the columns.
    case = fit_cases(2500, 7)
    if speed == "velocity":
        case["velocity"] = case.pop("froude") * np.sqrt(case["gravity"] * case["diameter"])
    keys = list(case)
    csv = tmp_path / "fit.csv"
    csv.write_text(",".join(keys) + "\n" + "".join(
        ",".join(repr(float(case[k][i])) for k in keys) + "\n" for i in range(2500)))
    rows = cli_json("predict", "--batch", csv)
    r = regolith.predict(**case, outputs=("z_stop", "froude"))
    assert sorted(r) == ["froude", "z_stop"]
    z = np.array([math.inf if row["z_stop"] is None else row["z_stop"] for row in rows])
    assert np.array_equal(r["z_stop"], z)
    assert np.array_equal(r["froude"], np.array([row["froude"] for row in rows]))
    assert np.isinf(z).any() and np.isfinite(z).any()
    with _quiet():   # every key: the same depth (no-arrest cases warn)
        full = regolith.predict(**{k: v[:100] for k, v in case.items()})
    assert np.array_equal(full["z_stop"], r["z_stop"][:100])


@pytest.mark.parametrize("path", [dict(f0_prime=6.2, h_prime=2.7, z1_ratio=0.4),      # by columns
                                  dict(friction_angle=30.0, bulk_density=1600.0)])    # case by case
def test_depth_alone_keeps_the_calibration_warnings(path):
    # The calibration warnings (Fr > 10, an implausible projectile density) are not lost when only
    # the depth is asked for: those of the CLI's predict, in element order, with their count.
    # (Every key adds the warnings of keys the depth alone does not compute, here the transition
    # Froude number beyond the double range.)
    import warnings
    case = dict(mass=[1.0, 1.0, 1.0, 0.001], diameter=0.1, gravity=9.81,   # the last far too light
                froude=[2.0, 12.0, 14.0, 3.0], **path)

    def messages(**extra):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            regolith.predict(**case, **extra)
        return [str(x.message) for x in w]

    count = " (3 of 4 elements warned)"
    depth = messages(outputs=("z_stop",))
    assert depth == [
        "Fr = 12 > 10: beyond the range the model was tested on (paper Sect. 4.3); extrapolated" + count,
        "Fr = 14 > 10: beyond the range the model was tested on (paper Sect. 4.3); extrapolated" + count,
        "projectile density 1.91 kg/m^3 is far from any solid material (tested: 1910 kg/m^3)" + count]
    assert messages()[:2] == depth[:2]


def test_fit_path_columns_name_a_bad_element():
    case = fit_cases(5000, 8)
    case["froude"][4321] = -1.0
    with pytest.raises(ValueError, match=r"^froude = -1 is out of range.*\(element 4321 of the broadcast"):
        regolith.predict(**case, outputs=("z_stop",))


def test_no_arrest_is_inf_with_its_regime():
    r = regolith.predict(**SPHERE, froude=2.0, f0_prime=0.9, h_prime=2.7, z1_ratio=0.4)
    assert str(r["regime"]) == "no_arrest"
    assert math.isinf(scalar(r["z_stop"])) and math.isinf(scalar(r["t_stop"]))
    assert np.ma.is_masked(r["fr_transition"])   # no Froude number gives an arrest


def test_bad_input_names_the_keyword_like_the_cli(cli):
    rc, _, err = cli("predict", "--mass", 1, "--diameter", 0.1, "--gravity", 9.81, "--froude", 1,
                     "--friction-angle", 95, "--bulk-density", 1600)
    assert rc == 2
    with pytest.raises(ValueError) as e:
        regolith.predict(**SPHERE, froude=1.0, friction_angle=95.0, bulk_density=1600.0)
    cli_message = err.strip().removeprefix("regolith predict: ")
    assert str(e.value) == cli_message.replace("--friction-angle", "friction_angle")
    assert str(e.value).startswith("friction_angle = 95 is out of range: must lie in [")


def test_bad_element_is_located():
    with pytest.raises(ValueError, match=r"^mass = -1 is out of range.*\(element 2 of the broadcast"):
        regolith.predict(mass=[1.0, 2.0, -1.0], diameter=0.1, gravity=9.81, froude=1.0,
                         friction_angle=30.0, bulk_density=1600.0)


def test_missing_and_unknown_inputs():
    with pytest.raises(ValueError, match=r"^mass is required \(kg\)$"):
        regolith.predict(diameter=0.1, gravity=9.81, froude=1.0, friction_angle=30.0,
                         bulk_density=1600.0)
    with pytest.raises(ValueError, match="give velocity or froude, not both"):
        regolith.predict(**SPHERE, velocity=1.0, froude=1.0, friction_angle=30.0,
                         bulk_density=1600.0)
    with pytest.raises(TypeError, match="friction_angel"):
        regolith.predict(**SPHERE, froude=1.0, friction_angel=30.0, bulk_density=1600.0)
    with pytest.raises(ValueError, match="outputs: depth is not a result key"):
        regolith.predict(**SPHERE, froude=1.0, friction_angle=30.0, bulk_density=1600.0,
                         outputs=("depth",))


def test_unused_input_warns():
    with pytest.warns(UserWarning, match="not used by"):
        regolith.predict(**SPHERE, froude=1.0, f0_prime=6.2, h_prime=2.7, z1_ratio=0.4,
                         projectile_density=2000.0)
