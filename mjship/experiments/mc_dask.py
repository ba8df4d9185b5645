"""Running the Monte Carlo experiment on a Dask cluster (``mjship mc --scheduler`` / ``--dask``).

:func:`mjship.experiments.paper_b.mc_run.run_experiment` (and :meth:`mjship.experiments.sweep.Sweep.run`) take any :class:`concurrent.futures.Executor`;
``distributed.Client.get_executor()`` is one.  Chunks are seeded by their position in the
experiment, not by the worker that runs them, so ``samples.csv`` is byte-identical whatever
runs it (tests/experiments/test_dask.py compares a ``LocalCluster`` with the local process pool).

From Python::

    from dask.distributed import Client, LocalCluster
    from mjship.experiments.paper_b.mc_run import run_experiment

    if __name__ == "__main__":  # LocalCluster starts worker processes: the guard is needed
        with LocalCluster(n_workers=2) as cluster, Client(cluster) as client:
            run_experiment(experiment, "out", executor=client.get_executor())

The workers need mjship (same version) installed.  Dask is an optional dependency:
``pip install 'mjship[dask]'``.
"""

from __future__ import annotations

import contextlib


class DaskUnavailable(RuntimeError):
    """``dask.distributed`` is not installed, or the scheduler cannot be reached (one-line reason)."""


@contextlib.contextmanager
def dask_executor(*, scheduler: str | None = None, workers: int | None = None, timeout: float = 10.0):
    """A ``concurrent.futures.Executor`` on a Dask cluster, closed on exit.

    Parameters
    ----------
    scheduler : address of a running scheduler (``tcp://host:8786``); None: start a
        ``LocalCluster`` of worker processes on this machine for the run.
    workers : number of local workers (None: Dask's default, one per core); only without ``scheduler``.
    timeout : seconds to wait for the scheduler.
    """
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise DaskUnavailable("running on Dask needs dask.distributed: pip install 'mjship[dask]'") from None
    cluster = None
    try:
        if scheduler is None:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
            client.register_plugin(_die_with_parent_plugin())
        else:
            try:
                client = Client(scheduler, timeout=timeout)
            except (OSError, TimeoutError, ValueError) as err:
                reason = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
                raise DaskUnavailable(f"--scheduler {scheduler!r}: cannot connect ({reason})") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()


def _die_with_parent_plugin():
    """A worker plugin: each local worker process ends with this process, however it ends (``kill -9``).

    Dask's own worker processes exit when the pipe from their parent closes, from a thread that needs
    the GIL; :func:`mjship.core.outdir.die_with_parent` asks the kernel instead (Linux), so a worker in
    the middle of a chunk ends at once too.  Only for the ``LocalCluster`` mjship starts, never for a
    user's scheduler.
    """
    from distributed.diagnostics.plugin import WorkerPlugin

    class DieWithParent(WorkerPlugin):
        name = "mjship-die-with-parent"

        def setup(self, worker) -> None:
            from mjship.core.outdir import die_with_parent

            die_with_parent()

    return DieWithParent()
