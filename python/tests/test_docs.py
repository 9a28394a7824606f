"""Every ```python block of README.md and docs/*.md runs as written (each alone, in a directory
where `rocketgym train` has written runs/linear-0/, the run the blocks load)."""

import glob
import os
import subprocess
import sys
import textwrap

import pytest

from rg_testutil import ROOT


def python_blocks():
    """(name, code) of every ```python block, an indented one (in a list item) dedented."""
    blocks = []
    for path in [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md"))):
        lines = open(path, encoding="utf-8").read().splitlines()
        start = None
        for i, line in enumerate(lines):
            if start is None and line.strip() == "```python":
                start, indent = i, line[: len(line) - len(line.lstrip())]
            elif start is not None and line.strip() == "```":
                body = [ln[len(indent):] if ln.startswith(indent) else ln for ln in lines[start + 1:i]]
                blocks.append((f"{os.path.relpath(path, ROOT)}:{start + 1}", textwrap.dedent("\n".join(body))))
                start = None
        assert start is None, f"{path}:{start + 1}: a ```python block that never ends"
    return blocks


BLOCKS = python_blocks()


def test_the_docs_have_python_blocks():
    names = [n for n, _ in BLOCKS]
    assert any(n.startswith("README.md:") for n in names) and any(n.startswith("docs/python.md:") for n in names)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("docs")
    r = subprocess.run([sys.executable, "-m", "rocketgym", "train", "--episodes", "3000", "--quiet"], cwd=d,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return d


@pytest.mark.parametrize("name, code", BLOCKS, ids=[n for n, _ in BLOCKS])
def test_a_docs_python_block_runs_as_written(name, code, workdir):
    r = subprocess.run([sys.executable, "-c", code], cwd=workdir, capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, f"{name}:\n{code}\n{r.stderr}"
