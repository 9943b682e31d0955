"""Type stubs of gyro's native module (gyro-py/src/lib.rs): the command line's runs behind
the functions of ``gyro`` (whose own annotations are in ``__init__.py``)."""

import os
from typing import Dict, List, Optional, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "SpecError",
    "RunError",
    "Spec",
    "simulate",
    "study",
    "case_lines",
    "run_case_lines",
    "merge_lines",
]

__version__: str

class SpecError(ValueError):
    """A spec that cannot be read or is invalid."""

    path: str
    line: Optional[int]
    column: Optional[int]
    field: str
    message: str

class RunError(RuntimeError):
    """A run that failed (exit status 1 of the command line)."""

@final
class Spec:
    """A spec, read and validated."""

    @staticmethod
    def default() -> Spec: ...
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Spec: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Spec: ...
    @property
    def path(self) -> str: ...
    @property
    def sha256(self) -> str: ...
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def single_gimbal(self) -> bool: ...
    @property
    def from_file(self) -> bool: ...

def simulate(spec: Optional[Spec], argv: List[str]) -> Tuple[str, List[str], List[npt.NDArray[np.float64]]]: ...
def study(spec: Optional[Spec], argv: List[str]) -> str: ...
def case_lines(argv: List[str]) -> List[str]: ...
def run_case_lines(lines: List[str], specs: Optional[Dict[str, str]] = None) -> List[str]: ...
def merge_lines(lines: List[str], study: str, specs: Optional[Dict[str, str]] = None) -> str: ...
