"""Every ```python example of python/README.md runs as printed, from a temporary folder
(not the repository root), and prints what its `# -> ` comments say: `...` stands for
anything (after a number: more digits), and each number agrees to the digits shown."""
import contextlib
import io
import os
import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / "python" / "README.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```", README.read_text(), re.S | re.M)
NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def expectations(block):
    return [m.group(1).strip() for m in re.finditer(r"#\s*->\s*(.*)$", block, re.M)]


def check_line(expected, actual):
    """Whether `actual` is what `expected` shows, numbers to the digits shown."""
    pattern, numbers, at = "", [], 0
    for m in re.finditer(rf"({NUMBER})(\.\.\.)?|\.\.\.", expected):
        pattern += re.escape(expected[at:m.start()])
        if m.group(1) is None:
            pattern += ".*"
        else:
            pattern += rf"({NUMBER})" if m.group(2) is None else rf"({NUMBER}\d*)"
            decimals = len(m.group(1).split(".")[1]) if "." in m.group(1) else 0
            numbers.append((float(m.group(1)), 0.5 * 10.0**-decimals + 1e-12))
        at = m.end()
    match = re.fullmatch(pattern + re.escape(expected[at:]), actual)
    return bool(match) and all(abs(float(v) - e) <= tol for v, (e, tol) in zip(match.groups(), numbers))


def test_the_readme_has_its_examples():
    assert len(BLOCKS) >= 3 and sum(len(expectations(b)) for b in BLOCKS) >= 6


def test_the_checker_refuses_what_it_should():
    assert check_line("(510, 3) 0.500...", "(510, 3) 0.50012773")
    assert not check_line("(510, 3) 0.500...", "(510, 3) 0.5012773")
    assert not check_line("{'target': 0.994...}", "{'target': 0.9951}") and check_line("a ... b", "a x y b")


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_a_readme_example_runs_as_printed(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert os.getcwd() != str(README.parents[1])
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(BLOCKS[index], f"{README}: example {index + 1}", "exec"), {"__name__": "__readme__"})
    printed, expected = out.getvalue().splitlines(), expectations(BLOCKS[index])
    remaining = iter(printed)  # in order: each expectation matches a later printed line
    for want in expected:
        assert any(check_line(want, line) for line in remaining), f"printed {printed}, README says {want!r}"
