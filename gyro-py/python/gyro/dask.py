"""Case lists on a Dask cluster: ``gyro.dask.run_cases(client, cases)``.

Any ``distributed.Client`` works — a ``LocalCluster``, dask-jobqueue's ``SLURMCluster``
or ``PBSCluster``, a Kubernetes cluster: the cases go to the workers in batches (each
batch one task, run in parallel on the worker's cores), a task whose worker dies runs
again on another, and the results are merged into the study's ``--json`` output, the
same dict as the serial run's (``gyro.power_map(...)``, ``gyro-sim power-map --json``).
The workers need ``gyro`` installed, not the spec files: the text of every spec the cases name
travels with the tasks, and each case checks it against the SHA-256 it was written with.

>>> from distributed import Client, LocalCluster
>>> import gyro, gyro.dask
>>> cases = gyro.cases("power-map", periods="4:6:1", amplitudes_deg="6:8:2")
>>> with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
...     result = gyro.dask.run_cases(client, cases, batch_size=2)
>>> result.to_xarray()
"""

from __future__ import annotations

import json as _json
from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

from . import RunError, StudyResult, _gyro, _spec_texts, merge

__all__ = ["run_cases"]


def _run_batch(lines: List[str], specs: Dict[str, str]) -> Union[List[str], Dict[str, str]]:
    """One task: the result lines of a batch of case lines (on a worker). A case's own
    failure (a run that failed, a refused case) is returned, not raised: it would fail
    the same way again, so Dask's retries are kept for failures of the worker."""
    try:
        return _gyro.run_case_lines(lines, specs)
    except RunError as e:
        return {"error": "RunError", "message": str(e)}
    except ValueError as e:
        return {"error": "ValueError", "message": str(e)}


def _lines(batch: Union[List[str], Dict[str, str]]) -> List[str]:
    """A task's result lines, or its case's failure raised here."""
    if isinstance(batch, dict):
        raise (RunError if batch["error"] == "RunError" else ValueError)(batch["message"])
    return batch


def run_cases(
    client: Any,
    cases: Iterable[Mapping[str, Any]],
    batch_size: int = 16,
    *,
    retries: int = 2,
    study: Optional[str] = None,
) -> StudyResult:
    """Runs ``cases`` (from :func:`gyro.cases`) on the workers of ``client`` in batches of
    ``batch_size`` and returns the merged result: the dict the study's ``--json`` prints
    (``PowerMap``, ``ChirpMap`` or ``SweepPto``, with ``to_xarray()``).

    A task whose worker dies (a node lost, a job killed) is run again on another worker
    by the scheduler (``distributed.scheduler.allowed-failures``, 3 by default); a task
    that raised (on the worker, not in gyro: out of memory, a broken install) is run
    again up to ``retries`` times. A case that fails raises its error here
    (:class:`gyro.RunError`, ``ValueError``) at once: it would fail again.
    """
    if not isinstance(batch_size, int) or isinstance(batch_size, bool) or batch_size < 1:
        raise ValueError(f"batch_size: expected a positive integer, found {batch_size!r}")
    cases = list(cases)
    if not cases:
        raise ValueError("cases: expected a case list (gyro.cases), found none")
    specs = _spec_texts(cases)
    lines = [_json.dumps(c) for c in cases]
    batches = [lines[i : i + batch_size] for i in range(0, len(lines), batch_size)]
    # Scattered once, not pickled into every task.
    specs_future = client.scatter([specs], broadcast=True)[0] if specs else specs
    futures = client.map(_run_batch, batches, specs=specs_future, retries=retries, pure=False)
    results = [_json.loads(r) for batch in client.gather(futures) for r in _lines(batch)]
    return merge(results, study)
