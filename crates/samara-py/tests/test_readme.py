"""The README's Python example (its ```pycon block), run with doctest."""

import doctest
import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[3]


def test_readme_python_example_prints_what_the_readme_says():
    readme = (REPO / "README.md").read_text()
    blocks = re.findall(r"```pycon\n(.*?)```", readme, flags=re.S)
    assert blocks, "the README has a pycon example"
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for i, block in enumerate(blocks):
        test = parser.get_doctest(block, {}, f"README pycon block {i}", "README.md", 0)
        result = runner.run(test)
        assert result.failed == 0, f"README pycon block {i}: {result.failed} examples differ (see above)"
