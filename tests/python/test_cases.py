# regolith.cases: the mission table is the CLI's `cases --format json`, and a case file reads as
# the cases layer reads it.
import math

import pytest

import regolith
import regolith.cases


def test_table_is_the_cli_table(cli_json, source_dir):
    folder = source_dir / "mission_cases"
    expected = cli_json("cases", folder)
    rows = regolith.cases.table([str(folder)])
    assert len(rows) == len(expected) > 0
    for row, want in zip(rows, expected):
        assert set(row) == set(want)
        for k, v in want.items():
            if v is None and row["outside_model"]:
                assert row[k] is None, k   # an event outside the model: no band
            else:
                assert row[k] == (math.inf if v is None else v), k   # null: unbounded band


def test_load_reads_a_case(source_dir):
    c = regolith.cases.load(str(source_dir / "mission_cases" / "paper-sphere-glass-beads.toml"))
    assert c["projectile"]["mass"]["value"] > 0
    assert c["gravity"]["value"] > 0
    lo, hi = c["material"]["friction_angle"]["min"], c["material"]["friction_angle"]["max"]
    assert 0 < lo <= hi < 90


def test_bad_file_is_a_value_error_naming_it(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('schema = "regolith-case-1"\nmision = "typo"\n')
    with pytest.raises(ValueError, match="bad.toml"):
        regolith.cases.load(str(bad))
