"""The type stubs (python/gyro/*.pyi) describe the package as it is at run time, and the
README's example type-checks against them under mypy --strict."""

import subprocess
import sys

from conftest import optional
from test_example import readme_python_block


def mypy(*args, cwd):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, timeout=600, cwd=cwd)


def test_the_stubs_are_the_runtime_api(tmp_path):
    optional("mypy")
    p = mypy("mypy.stubtest", "gyro", cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr


def test_the_readme_example_type_checks_strictly(tmp_path):
    optional("mypy")
    (tmp_path / "example.py").write_text(readme_python_block())
    p = mypy("mypy", "--strict", "--no-incremental", "example.py", cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
