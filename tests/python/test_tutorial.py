"""docs/tutorial-python.md and the README's example, executed: every python block in order, in one namespace, from
the checkout's folder (as the tutorial tells a reader to run it)."""
import os
import re

SOURCE = os.environ["KRON_TEST_SOURCE_DIR"]


def test_tutorial_runs_as_written(monkeypatch):
    with open(os.path.join(SOURCE, "docs", "tutorial-python.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert len(blocks) >= 8
    monkeypatch.chdir(SOURCE)
    namespace = {}
    for k, code in enumerate(blocks):
        exec(compile(code, f"tutorial-python.md, block {k + 1}", "exec"), namespace)
    assert os.path.getsize(os.path.join(SOURCE, "results", "tutorial", "nadir.png")) > 10000


def test_readme_example_runs_as_written(monkeypatch):
    with open(os.path.join(SOURCE, "README.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(SOURCE)
    exec(compile(blocks[0], "README.md", "exec"), {})
