"""docs/python-example.py runs top to bottom and says what it should."""

import subprocess
import sys

from conftest import ROOT, optional


def test_the_notebook_example_runs():
    optional("pandas"), optional("xarray"), optional("distributed")
    p = subprocess.run(
        [sys.executable, str(ROOT / "docs" / "python-example.py")],
        capture_output=True, text=True, timeout=300, cwd=ROOT,
    )
    assert p.returncode == 0, p.stderr
    assert "pitch_deg: expected an amplitude in degrees" in p.stdout
    assert "Dask result equals the in-process one: True" in p.stdout


def readme_python_block() -> str:
    """The Python example under README's third command (the first ```python block)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("```python\n") + len("```python\n")
    return text[start : text.index("```", start)]


def test_the_readme_example_runs():
    optional("pandas"), optional("xarray")
    block = readme_python_block()
    assert len(block.strip().splitlines()) == 6
    p = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    first = p.stdout.splitlines()[0].split()
    # At T = 5 s, 8°, c_PTO = 4000 the gimbal rotates (gyro.regime: rotation, period 1,
    # 9.08 kW): kilowatts over the 300 s from rest, and ε̇ < 0 at the end.
    assert 1e3 < float(first[0]) < 2e4 and float(first[1]) < 0, p.stdout
    assert "<xarray.Dataset>" in p.stdout and "best_mean_power_w" in p.stdout
