"""The package's types: the native module's stub (python/gyro/_gyro.pyi) describes it as it
is at run time, the package's own annotations pass mypy --strict, and so does the README's
example against them."""

import subprocess
import sys
from pathlib import Path

from conftest import optional
from test_example import readme_python_block

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "gyro"


def mypy(*args, cwd):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, timeout=600, cwd=cwd)


def test_the_native_stub_is_the_runtime_api(tmp_path):
    optional("mypy")
    p = mypy("mypy.stubtest", "gyro._gyro", cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr


def test_the_package_type_checks_strictly(tmp_path):
    optional("mypy")
    p = mypy("mypy", "--strict", "--no-incremental", "-p", "gyro", cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr


def test_the_readme_example_type_checks_strictly(tmp_path):
    optional("mypy")
    (tmp_path / "example.py").write_text(readme_python_block())
    p = mypy("mypy", "--strict", "--no-incremental", "example.py", cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr


def test_every_flag_group_has_a_kind():
    """The keyword tables are read from the TypedDicts' `Annotated` kinds: a keyword typed
    without one would fail at import, and every command's table is non-empty."""
    import gyro

    assert all(gyro._FLAGS[c] for c in gyro._FLAGS)
    assert gyro._FLAGS["simulate"]["q0"] == gyro._NAMED
    assert gyro._FLAGS["optimize"]["vary"] == gyro._BOUNDS
