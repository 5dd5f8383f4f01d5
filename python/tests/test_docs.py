"""The Python blocks of docs/python.md and README.md run, in order, as one script each: the documentation cannot
drift from the module. They run in a scratch directory where examples/ and validation/ are links to the
repository's."""
import os
import re

from conftest import ROOT


def run_blocks(document, directory, monkeypatch):
    """Executes the ```python blocks of `document` (relative to the repository) in order; returns how many."""
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / document).read_text(), flags=re.S)
    for name in ("examples", "validation"):
        os.symlink(ROOT / name, directory / name)
    monkeypatch.chdir(directory)
    namespace = {}
    for i, block in enumerate(blocks):
        try:
            exec(compile(block, f"{document} block {i}", "exec"), namespace)
        except Exception as e:  # the block's number and text make the failure findable
            raise AssertionError(f"{document} block {i} fails:\n{block}") from e
    return len(blocks)


def test_the_python_blocks_of_the_python_documentation_run(tmp_path, monkeypatch):
    assert run_blocks("docs/python.md", tmp_path, monkeypatch) >= 8
    assert (tmp_path / "out" / "twist" / "stats.json").exists()


def test_the_python_block_of_the_readme_runs(tmp_path, monkeypatch):
    assert run_blocks("README.md", tmp_path, monkeypatch) == 1
    assert (tmp_path / "out" / "validation.json").exists()
