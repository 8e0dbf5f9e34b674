"""docs/python.md starts from the loop of examples/python/closed_loop.py,
which scripts/test runs: the guide's code block is that file's code."""

import re

from conftest import ROOT


def test_the_guide_shows_the_example_that_ci_runs():
    guide = (ROOT / "docs" / "python.md").read_text()
    block = re.search(r"```python\n(.*?)```", guide, re.S).group(1)
    assert block.strip() and block in (ROOT / "examples" / "python" / "closed_loop.py").read_text()
