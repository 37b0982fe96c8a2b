# docs/python.md is run as written: its ```python blocks, in order, in one namespace, in a
# temporary folder (the figure lands there), from the source tree's mission cases.
import os
import re

import pytest


def test_python_page_runs(source_dir, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    text = (source_dir / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no python block"
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.chdir(tmp_path)
    os.symlink(source_dir / "mission_cases", tmp_path / "mission_cases")
    namespace = {}
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), namespace)
    assert namespace["figure_file"].stat().st_size > 0   # the figures were drawn
    assert namespace["posterior_file"].stat().st_size > 0
