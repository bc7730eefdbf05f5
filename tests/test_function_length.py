"""No function over 80 lines of code, no module over 400 lines, anywhere in the package.

Issue 13 found functions of 140-220 lines (``predict``, ``solve_extended``, ``extract``);
this keeps every one short enough to read on one screen. A function's length is its
lines without its docstring (the signature counts: ``predict``'s 37 keywords are part of
what a reader has to take in); a module's length is all of its lines.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "lipsl"
MAX_FUNCTION = 80
MAX_MODULE = 400
FILES = sorted(PACKAGE.rglob("*.py"))


def _code_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines of a function definition without its docstring."""
    length = node.end_lineno - node.lineno + 1
    first = node.body[0]
    if ast.get_docstring(node, clean=False) is not None:
        length -= first.end_lineno - first.lineno + 1
    return length


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_functions_and_modules_are_short(path):
    text = path.read_text()
    assert text.count("\n") <= MAX_MODULE, f"{path.name}: {text.count(chr(10))} lines"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            length = _code_lines(node)
            assert length <= MAX_FUNCTION, f"{path.name}:{node.lineno} {node.name}: {length} lines"


def test_the_measure_counts_code_not_docstrings():
    src = 'def f():\n    """Doc.\n\n    More.\n    """\n    a = 1\n    return a\n'
    node = ast.parse(src).body[0]
    assert _code_lines(node) == 3
