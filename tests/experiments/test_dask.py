"""The Monte Carlo experiment on Dask: byte-identical samples.csv against the local process pool."""

import pytest

distributed = pytest.importorskip("distributed")

from mjship.cli import main  # noqa: E402
from mjship.experiments.paper_b.mc_run import run_experiment  # noqa: E402
from tests.experiments.test_montecarlo import SMALL, _toml, small  # noqa: E402


@pytest.fixture(scope="module")
def cluster():
    """One worker process (chunks are pickled to it and back), one thread, no dashboard."""
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        yield cluster


def test_local_cluster_gives_byte_identical_samples(tmp_path, cluster):
    # The same experiment (chunk 2 in both, so that the resolved scenario in summary.json is the same)
    # on the local process pool (the default executor) and on Dask.
    run_experiment(small(montecarlo={"chunk": 2}), tmp_path / "pool", progress=False)
    with distributed.Client(cluster) as client:
        run_experiment(
            small(montecarlo={"chunk": 2}), tmp_path / "dask", executor=client.get_executor(), progress=False
        )
    for name in ("samples.csv", "summary.json", "table1.md"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "pool" / name).read_bytes(), name
    assert len((tmp_path / "dask" / "samples.csv").read_text().splitlines()) == 1 + 2 * 7


def _scenario(tmp_path):
    path = tmp_path / "mc.toml"
    path.write_text(
        "".join(
            f"[{section}]\n" + "".join(f"{k} = {_toml(v)}\n" for k, v in table.items())
            for section, table in SMALL.items()
        )
    )
    return path


@pytest.mark.slow  # ~14 s: starts a Dask cluster and the CLI twice
def test_cli_scheduler_and_bad_address(tmp_path, cluster, capsys):
    path = _scenario(tmp_path)
    args = ["mc", str(path), "--samples", "3", "--quiet"]
    assert main(args + ["--out", str(tmp_path / "local"), "--workers", "1"]) == 0
    assert main(args + ["--out", str(tmp_path / "remote"), "--scheduler", cluster.scheduler_address]) == 0
    local, remote = (tmp_path / d / "samples.csv" for d in ("local", "remote"))
    assert remote.read_bytes() == local.read_bytes()
    capsys.readouterr()
    assert main(args + ["--out", str(tmp_path / "bad"), "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--scheduler 'tcp://127.0.0.1:9': cannot connect" in err[0]
    assert not (tmp_path / "bad").exists()
    assert main(args + ["--out", str(tmp_path / "both"), "--dask", "--scheduler", "tcp://x:1"]) == 2


@pytest.mark.slow  # ~11 s: a sweep on a Dask cluster
def test_a_sweep_on_the_scheduler_writes_the_local_bytes(tmp_path, cluster, capsys):
    """A [sweep] (any vessel; here the container ship's Tytus gains) takes --scheduler too."""
    args = [
        "mc",
        "container-mc-tytus-heading",
        "--samples",
        "2",
        "--quiet",
        "--set",
        "scenario.duration=10.0",
        "--set",
        "sweep.chunk=1",
    ]
    assert main(args + ["--out", str(tmp_path / "local")]) == 0
    assert main(args + ["--out", str(tmp_path / "remote"), "--scheduler", cluster.scheduler_address]) == 0
    for name in ("samples.csv", "summary.json"):
        assert (tmp_path / "remote" / name).read_bytes() == (tmp_path / "local" / name).read_bytes(), name
    capsys.readouterr()
    assert main(args + ["--out", str(tmp_path / "bad"), "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--scheduler 'tcp://127.0.0.1:9': cannot connect" in err[0]
    assert not (tmp_path / "bad").exists()


def test_default_chunk_follows_the_clusters_workers(cluster):
    """A Dask executor says how many workers (threads) it has: the default chunks give each of them work."""
    from mjship.experiments.paper_b.montecarlo import CHUNKS_PER_WORKER, default_chunk, executor_workers

    with distributed.Client(cluster) as client:
        executor = client.get_executor()
        assert executor_workers(executor) == 1
        cluster.scale(2)
        client.wait_for_workers(2, timeout=60)
        assert executor_workers(executor) == 2
        cluster.scale(1)
    experiment = small(montecarlo={"chunk": None, "samples": 9})
    size = default_chunk(9, 2, 2)
    assert 2 * -(-9 // size) >= CHUNKS_PER_WORKER * 2
    assert len(experiment.chunks(size)) == 2 * -(-9 // size)
