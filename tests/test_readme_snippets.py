"""The README's dm_control snippet runs exactly as written."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def _python_block_after(heading: str) -> str:
    text = README.read_text()
    start = text.index(heading)
    m = re.compile(r"```python\n(.*?)```", re.S).search(text, start)
    assert m is not None, f"no python block after {heading!r}"
    return m.group(1)


def test_dm_control_snippet_runs_as_written(capsys):
    code = _python_block_after("## dm_control task suite")
    assert "def policy" in code  # it defines what it uses
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)
    env, ts = namespace["env"], namespace["ts"]
    assert ts.last()
    assert namespace["spec"].shape == (2,)
    assert abs(env.physics.time() - 20.0) < 1e-9  # the whole 20 s episode ran
    printed = capsys.readouterr().out
    assert all(f"'{term}'" in printed for term in env.task.reward_terms(env.physics))


def test_readme_commands_write_distinct_folders():
    """Following the README top to bottom never points two commands at one --out (only --resume reuses one)."""
    text = README.read_text()
    outs = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            m = re.search(r"--out\s+(\S+)", line.split("#")[0])
            if m and "--resume" not in line and "--force" not in line:
                outs.append(m.group(1))
    assert len(outs) > 15
    assert len(outs) == len(set(outs)), sorted(o for o in outs if outs.count(o) > 1)


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), re.S)


def test_readme_python_snippets_use_their_own_folders():
    """The Python Monte Carlo snippets (plain and Dask) write folders no command above them wrote."""
    text = README.read_text()
    outs = set()
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        outs.update(re.findall(r"--out\s+(\S+)", block))
    outs.update(re.findall(r"`mjship [^`]*--out\s+(\S+)", text))  # commands in the prose
    folders = [f for block in _python_blocks() for f in re.findall(r'run_experiment\([^,]+,\s*"([^"]+)"', block)]
    assert len(folders) == 2, folders
    assert len(set(folders)) == 2 and not set(folders) & outs, (folders, sorted(outs))


def test_readme_dask_snippet_is_guarded_and_self_contained():
    """LocalCluster's workers re-import the script: everything but imports sits under the main guard."""
    import ast

    (code,) = [b for b in _python_blocks() if "LocalCluster" in b]
    tree = ast.parse(code)
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        assert isinstance(node, ast.If) and ast.unparse(node.test) == "__name__ == '__main__'", ast.unparse(node)
    imported = {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom) for a in n.names}
    assert {"run_experiment", "Experiment", "load_scenario"} <= imported
