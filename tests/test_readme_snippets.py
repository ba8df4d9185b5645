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
