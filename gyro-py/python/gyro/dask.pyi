from typing import Any, Iterable, Mapping, Optional

from . import StudyResult

__all__ = ["run_cases"]

def run_cases(
    client: Any,
    cases: Iterable[Mapping[str, Any]],
    batch_size: int = 16,
    *,
    retries: int = 2,
    study: Optional[str] = None,
) -> StudyResult: ...
