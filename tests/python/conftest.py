# Shared fixtures of the Python module's tests: the built `regolith` executable (REGOLITH_BINARY)
# and the source tree (REGOLITH_SOURCE_DIR), both set by ctest (tests/CMakeLists.txt).
import json
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("REGOLITH_SOURCE_DIR", pathlib.Path(__file__).parents[2])).resolve()


@pytest.fixture(scope="session")
def cli():
    """Runs the built executable; returns (exit status, stdout, stderr)."""
    binary = os.environ.get("REGOLITH_BINARY")
    if not binary:
        pytest.skip("REGOLITH_BINARY is not set (run through ctest)")

    def run(*args, cwd=None):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args, cwd=None):
        rc, out, err = cli(*args, "--format", "json", cwd=cwd)
        assert rc == 0, err
        return json.loads(out)

    return run
