# regolith.telemetry.measure against the command line: the same samples as arrays and as a foreign
# CSV give the same numbers (the same reader checks, unit guards and measurement); bad input named
# as a keyword.
import numpy as np
import pytest

import regolith

G, D = 9.81, 0.1   # the paper's 1 kg, 10 cm sphere at 1 g


@pytest.fixture(scope="module")
def samples(tmp_path_factory, cli):
    """A noisy accelerometer record (specific force, up axis) of a 1 m/s impact, and its CSV."""
    d = tmp_path_factory.mktemp("telemetry")
    traj = d / "traj.csv"
    rc, _, err = cli("predict", "--mass", 1, "--diameter", D, "--gravity", G, "--velocity", 1,
                     "--friction-angle", 35, "--bulk-density", 1400, "--trajectory", traj,
                     "--samples", 4000)
    assert rc == 0, err
    rows = [l.split(",") for l in traj.read_text().splitlines() if l and not l.startswith(("#", "t,"))]
    t = np.array([float(r[0]) for r in rows])
    kin = np.array([float(r[3]) for r in rows])   # kinematic, positive down
    # 20 ms of free fall before contact, then the collision and 30 ms at rest; 10 kHz.
    ts = np.arange(-0.02, t[-1] + 0.03, 1e-4)
    k = np.interp(ts, t, kin, left=G, right=0.0)
    rng = np.random.default_rng(4)
    sf_up = (G - k) + 0.01 * np.max(np.abs(k)) * rng.standard_normal(ts.size)
    csv = d / "trace.csv"
    csv.write_text("time,acc\n" + "".join(f"{x!r},{y!r}\n" for x, y in zip(ts, sf_up)))
    return ts, sf_up, csv


OPTIONS = dict(signal="specific_force", positive="up", gravity=G, diameter=D)


def cli_args(**kw):
    out = []
    for k, v in kw.items():
        out += ["--" + k.replace("_", "-"), str(v).replace("_", "-")]
    return out


@pytest.mark.parametrize("extra", [{}, dict(velocity=1.0, velocity_sigma=0.01)])
def test_the_same_as_the_cli(cli_json, samples, extra):
    ts, sf_up, csv = samples
    want = cli_json("telemetry", csv, "--columns", "time,acc", "--time-unit", "s",
                    "--accel-unit", "m/s2", *cli_args(**OPTIONS, **extra))
    got = regolith.telemetry.measure(ts, sf_up, **OPTIONS, **extra)
    for key, value in want.items():
        assert got[key] == value, key
    assert got["trace"]["t"].shape == ts.shape
    assert got["z_stop"] == pytest.approx(0.0212, rel=0.05)   # the model's depth at 1 m/s


def test_three_axes_and_the_norm(samples):
    ts, sf_up, _ = samples
    zero = np.zeros_like(ts)
    one = regolith.telemetry.measure(ts, sf_up, **OPTIONS)
    three = regolith.telemetry.measure(ts, ax=zero, ay=zero, az=sf_up, axis="z", **OPTIONS)
    assert three["z_stop"] == one["z_stop"]
    norm = regolith.telemetry.measure(ts, ax=zero, ay=zero, az=np.abs(sf_up), axis="norm", **OPTIONS)
    assert any("loses the sign" in w for w in norm["warnings"])


@pytest.mark.parametrize("change,words", [
    (dict(t_scale=1e3), "time_unit = s gives"),            # ms read as s: named, with the unit
    (dict(signal="specific"), "signal = specific is not accepted"),
    (dict(velocity_sigma=0.01), "velocity_sigma needs velocity"),
    (dict(diameter=-1.0), "diameter = -1 is out of range"),
    (dict(axis="z"), "axis needs ax, ay and az"),
])
def test_bad_input_is_a_value_error_naming_the_keyword(samples, change, words):
    ts, sf_up, _ = samples
    kw = dict(OPTIONS)
    scale = change.pop("t_scale", 1.0)
    kw.update(change)
    with pytest.raises(ValueError, match=words):
        regolith.telemetry.measure(ts * scale, sf_up, **kw)
    with pytest.raises(ValueError, match="t must be a 1-D array"):
        regolith.telemetry.measure(np.zeros((3, 3)), sf_up, **OPTIONS)


@pytest.mark.parametrize("extra,switches", [({}, []),
                                            (dict(velocity=1.0, velocity_sigma=0.01), ["no_duration"])])
def test_measured_and_inverted_in_one_call_as_the_cli(cli_json, samples, extra, switches):
    # The composition of the command (the joint likelihood with the trace's error covariance),
    # not the returned numbers inverted by hand: the same interval to the last digit.
    ts, sf_up, csv = samples
    inv = dict(invert=True, solve_for="friction_angle", mass=1.0, bulk_density=1400)
    want = cli_json("telemetry", csv, "--columns", "time,acc", "--time-unit", "s",
                    "--accel-unit", "m/s2", *cli_args(**OPTIONS, **extra),
                    *["--" + s.replace("_", "-") for s in switches],
                    "--invert", "--solve-for", "friction-angle", "--mass", "1",
                    "--bulk-density", "1400")
    got = regolith.telemetry.measure(ts, sf_up, **OPTIONS, **extra, **{s: True for s in switches},
                                     **inv)
    assert got["z_stop"] == want["z_stop"]
    for key in ("median", "map", "flags", "messages", "evaluations", "nuisance"):
        assert got["inversion"][key] == want["inversion"][key], key
    for key in ("ci68", "ci95"):
        assert list(got["inversion"][key]) == want["inversion"][key], key
    assert 25 < got["inversion"]["median"] < 45   # the trace's truth: 35 deg


@pytest.mark.parametrize("change,words", [
    (dict(solve_for=None), "solve_for is required with invert=True"),
    (dict(friction_angle=30), "friction_angle cannot be given with solve_for=friction_angle"),
    (dict(bulk_density=None), "bulk_density is required with solve_for=friction_angle"),
    (dict(mass=None), "mass is required with invert=True"),
    (dict(model_sigma=1.5), r"model_sigma = 1.5 is out of range: must be in \[0, 1\)"),
    (dict(invert=False), "need invert=True"),
])
def test_bad_inversion_input_is_a_value_error_before_any_work(samples, change, words):
    ts, sf_up, _ = samples
    kw = dict(OPTIONS, invert=True, solve_for="friction_angle", mass=1.0, bulk_density=1400)
    kw.update(change)
    with pytest.raises(ValueError, match=words):
        regolith.telemetry.measure(ts, sf_up, **kw)
