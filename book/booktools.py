"""Helpers shared by the chapters of the book (not part of ``rot3d``).

The chapters import this module in their first cell (``import
booktools``; the notebooks run with ``book/`` as working directory). It
keeps machinery out of the reading path:

- :func:`setup` sets how NumPy and SymPy print and the matplotlib style,
  so that text outputs and figures are drawn for the text column;
- :func:`check` turns a set of claims into one compact, visible table
  and fails the cell (so nbval and the book build) if a claim fails;
- :func:`table` renders a small Markdown table.

Widths: at 1280 px the text column of sphinx-book-theme is 752 px wide
and a code cell holds 77 characters of its 14 px monospace font. Code
lines (``book/ruff.toml``) and NumPy text output keep to
:data:`CODE_COLUMNS`. Figures are drawn :data:`FIGURE_WIDTH` inches wide
at :data:`FIGURE_DPI` dots per inch, so that they are shown at their
natural size, fonts legible, not shrunk.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any, ClassVar

import numpy as np

#: Characters of a code line and of a text output line.
CODE_COLUMNS = 72
#: Width of a full-column figure in inches, and its resolution.
FIGURE_WIDTH = 7.0
FIGURE_DPI = 100

_STYLE = {
    "figure.figsize": (FIGURE_WIDTH, 3.6),
    "figure.dpi": FIGURE_DPI,
    "savefig.dpi": FIGURE_DPI,
    "font.size": 11,
    "axes.titlesize": 11,
    "axes.labelsize": 11,
    "legend.fontsize": 10,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "figure.constrained_layout.use": True,
}


def setup() -> None:
    """Printing and plotting settings of every chapter (first cell).

    NumPy prints 6 digits, no scientific notation for tiny numbers,
    lines of at most :data:`CODE_COLUMNS`; SymPy prints MathJax LaTeX
    (no PNG fallback); matplotlib draws for the text column.
    """
    np.set_printoptions(
        precision=6, suppress=True, linewidth=CODE_COLUMNS
    )
    try:
        import sympy
    except ImportError:  # numerical cells run without SymPy
        pass
    else:
        sympy.init_printing(use_latex="mathjax")
    try:
        import matplotlib
    except ImportError:
        pass
    else:
        matplotlib.rcParams.update(_STYLE)


def _error_text(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "exact" if value else "FAILS"
    return f"{float(value):.1e}"


def check(
    claims: Mapping[str, Any],
    tol: float = 1e-12,
    *,
    header: str = "max error",
) -> None:
    """Assert a set of claims and print them as one table.

    Parameters
    ----------
    claims : mapping of str to bool or float
        Each key states a claim (plain text). A ``bool`` value is an
        exact (symbolic or bitwise) check and must be ``True``; a number
        is the largest error of a numerical check and must be finite and
        at most `tol`.
    tol : float
        Tolerance of the numerical claims.
    header : str
        Title of the second column.

    Raises
    ------
    AssertionError
        Naming every claim that does not hold.

    Examples
    --------
    >>> check({"1 + 1 = 2": 1 + 1 == 2, "|cos^2 + sin^2 - 1|": 1.1e-16})
    claim                max error
    1 + 1 = 2                exact
    |cos^2 + sin^2 - 1|    1.1e-16
    """
    if not claims:
        raise ValueError("claims is empty: nothing to check")
    failed = []
    for claim, value in claims.items():
        if isinstance(value, (bool, np.bool_)):
            ok = bool(value)
        else:
            number = float(value)
            ok = bool(np.isfinite(number) and number <= tol)
        if not ok:
            failed.append(
                f"{claim}: {_error_text(value)} (tolerance {tol:.0e})"
            )
    if failed:
        raise AssertionError("claims that fail:\n" + "\n".join(failed))
    width = max(len("claim"), *(len(claim) for claim in claims))
    values = [_error_text(value) for value in claims.values()]
    right = max(len(header), *(len(v) for v in values))
    lines = [f"{'claim':<{width}}  {header:>{right}}"]
    lines += [
        f"{claim:<{width}}  {v:>{right}}"
        for claim, v in zip(claims, values, strict=True)
    ]
    print("\n".join(lines))


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3g}"
    return str(value).replace("|", r"\|")


def table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Any:
    """A Markdown table for the page (``IPython.display.Markdown``).

    Floats are shown with three significant digits; ``|`` in a cell is
    escaped.
    """
    from IPython.display import Markdown

    lines = [
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---" for _ in header) + "|",
    ]
    lines += [
        "| " + " | ".join(_cell(value) for value in row) + " |"
        for row in rows
    ]
    return Markdown("\n".join(lines))


# --- Chapters 3 and 4 (quaternions, Euler angles) ---------------


def sum_over_lines(
    lhs: Any, terms: Sequence[Any], per_line: int = 2
) -> Any:
    """Display ``lhs = terms[0] + terms[1] + ...`` on several lines.

    A long SymPy sum does not fit the text column on one line. This
    renders it with :func:`aligned`, `per_line` terms on each line.
    A term whose LaTeX starts with a minus sign is joined with ``-``.
    """
    import sympy

    if not terms or per_line < 1:
        raise ValueError("need at least one term and per_line >= 1")
    pieces = [sympy.latex(term) for term in terms]

    def joined(chunk: Sequence[str], first: bool) -> str:
        text = ""
        for k, piece in enumerate(chunk):
            if piece.startswith("-"):
                text += " - " + piece[1:].lstrip()
            elif k > 0 or not first:
                text += " + " + piece
            else:
                text += piece
        return text.strip()

    rows = [
        (lhs if start == 0 else None,
         joined(pieces[start : start + per_line], start == 0))
        for start in range(0, len(pieces), per_line)
    ]
    return aligned(rows)


# --- Chapters 1 and 2 (linear algebra, SO(3)) -----------------------


def aligned(rows: Iterable[tuple[Any, Any]]) -> Any:
    """Equations one per line, aligned at ``=`` (IPython ``Math``).

    A list of SymPy equations is displayed on one line and soon is wider
    than the text column; this shows each ``lhs = rhs`` on its own line.

    Parameters
    ----------
    rows : iterable of (lhs, rhs)
        Each side is a SymPy object (printed with ``sympy.latex``) or a
        string of LaTeX. A row with ``lhs`` None continues the previous
        right-hand side on a new line (``rhs`` then usually starts with
        ``+``).

    Examples
    --------
    >>> aligned([("x", "1"), ("y", "2")]).data
    '\\\\begin{aligned} x &= 1 \\\\\\\\ y &= 2 \\\\end{aligned}'
    """
    from IPython.display import Math

    def tex(side: Any) -> str:
        if isinstance(side, str):
            return side
        import sympy

        return sympy.latex(side)

    lines = [
        rf"&\quad {tex(rhs)}"
        if lhs is None
        else f"{tex(lhs)} &= {tex(rhs)}"
        for lhs, rhs in rows
    ]
    if not lines:
        raise ValueError("rows is empty: nothing to display")
    return Math(
        r"\begin{aligned} " + r" \\ ".join(lines) + r" \end{aligned}"
    )


# --- Chapter 5 (pros and cons): counting operations, naming the CPU ---


class Counted:
    """A number that counts the arithmetic done with it.

    ``+`` and ``-`` count as ``add``, ``*`` and ``** 2`` as ``mul``,
    ``/`` as ``div``, a sign change ``-x`` as ``neg`` (compilers merge
    it into a neighbouring addition); :func:`sqrt` and the
    trigonometric functions of this module count as ``sqrt`` and
    ``trig``. An operation between two plain numbers (a constant) is
    not counted; one with a plain number, such as ``2 * x`` or
    ``0 * x``, is. The value may be a float or a SymPy expression, so
    one program can be counted, evaluated and proved. Do not use the
    built-in ``sum`` (it adds a 0 first, and that add is counted).
    """

    __slots__ = ("value",)
    tally: ClassVar[dict[str, int]] = {}

    def __init__(self, value: Any) -> None:
        self.value = _value(value)

    @classmethod
    def _op(cls, kind: str, value: Any) -> Counted:
        cls.tally[kind] = cls.tally.get(kind, 0) + 1
        return cls(value)

    def __add__(self, other: Any) -> Counted:
        return self._op("add", self.value + _value(other))

    def __radd__(self, other: Any) -> Counted:
        return self._op("add", _value(other) + self.value)

    def __sub__(self, other: Any) -> Counted:
        return self._op("add", self.value - _value(other))

    def __rsub__(self, other: Any) -> Counted:
        return self._op("add", _value(other) - self.value)

    def __mul__(self, other: Any) -> Counted:
        return self._op("mul", self.value * _value(other))

    def __rmul__(self, other: Any) -> Counted:
        return self._op("mul", _value(other) * self.value)

    def __truediv__(self, other: Any) -> Counted:
        return self._op("div", self.value / _value(other))

    def __rtruediv__(self, other: Any) -> Counted:
        return self._op("div", _value(other) / self.value)

    def __neg__(self) -> Counted:
        return self._op("neg", -self.value)

    def __pow__(self, exponent: int) -> Counted:
        if exponent != 2:
            raise ValueError("only squares are counted (x**2: one mul)")
        return self._op("mul", self.value * self.value)

    def __float__(self) -> float:
        return float(self.value)

    def __repr__(self) -> str:
        return f"Counted({self.value!r})"


def _value(x: Any) -> Any:
    return x.value if isinstance(x, Counted) else x


def _function(kind: str, name: str, *args: Any) -> Any:
    values = [_value(a) for a in args]
    if any(type(v).__module__.startswith("sympy") for v in values):
        import sympy

        result = getattr(sympy, name)(*values)
    else:
        import math

        result = getattr(math, name)(*values)
    if any(isinstance(a, Counted) for a in args):
        return Counted._op(kind, result)
    return result


def sqrt(x: Any) -> Any:
    """Square root, counted as ``sqrt`` (math or SymPy underneath)."""
    return _function("sqrt", "sqrt", x)


def sin(x: Any) -> Any:
    """Sine, counted as ``trig``."""
    return _function("trig", "sin", x)


def cos(x: Any) -> Any:
    """Cosine, counted as ``trig``."""
    return _function("trig", "cos", x)


def asin(x: Any) -> Any:
    """Arc sine, counted as ``trig``."""
    return _function("trig", "asin", x)


def atan2(y: Any, x: Any) -> Any:
    """Two-argument arc tangent, counted as ``trig``."""
    return _function("trig", "atan2", y, x)


#: The kinds of operation :func:`count_ops` reports, in this order.
OPERATIONS = ("mul", "add", "neg", "div", "sqrt", "trig")


def count_ops(func: Any, *args: Any) -> tuple[dict[str, int], Any]:
    """Run ``func`` on counting copies of ``args``; count what it does.

    Each argument (a number, or a nested sequence or array of numbers)
    is copied with its numbers made :class:`Counted`. Returns the
    counts, a dict with the keys :data:`OPERATIONS`, and the result of
    ``func`` with its numbers unwrapped (lists stay lists).

    >>> counts, r = count_ops(lambda a, b: a[0] * b[0] + a[1] * b[1],
    ...                       [1.0, 2.0], [3.0, 4.0])
    >>> counts["mul"], counts["add"], r
    (2, 1, 11.0)
    """

    def wrap(a: Any) -> Any:
        if isinstance(a, (list, tuple, np.ndarray)):
            return [wrap(x) for x in a]
        return Counted(a.item() if isinstance(a, np.generic) else a)

    def unwrap(a: Any) -> Any:
        if isinstance(a, (list, tuple)):
            return type(a)(unwrap(x) for x in a)
        return _value(a)

    Counted.tally = {}
    result = func(*[wrap(a) for a in args])
    counts = {kind: Counted.tally.get(kind, 0) for kind in OPERATIONS}
    return counts, unwrap(result)


def cpu_name() -> str:
    """The processor's model name, as ``lscpu`` reports it.

    Every timing in the book names the processor it was measured on.
    Falls back to ``platform.processor()`` where ``lscpu`` is missing.
    """
    import platform
    import subprocess

    try:
        out = subprocess.run(
            ["lscpu"], capture_output=True, text=True, check=True,
            env={"LC_ALL": "C", "PATH": "/usr/bin:/bin"},
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        out = ""
    for line in out.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "Model name" and value.strip():
            return value.strip()
    return platform.processor() or platform.machine() or "unknown"


# -------------------------------------------------------------------
# Chapter 8 (random rotations) and chapter 9 (summary, cheat-sheet)
# -------------------------------------------------------------------

#: A Kolmogorov-Smirnov test that should find the claimed law fails the
#: cell when its p-value is below this ...
KS_PASS_P = 1e-3
#: ... and a test that should reject the law fails it unless its p-value
#: is below this.
KS_REJECT_P = 1e-10


def _p_text(p: float) -> str:
    return f"< {KS_REJECT_P:.0e}" if p < KS_REJECT_P else f"{p:.3g}"


def ks_table(
    tests: Mapping[str, tuple[Any, Any]],
    *,
    rejected: Iterable[str] = (),
) -> None:
    """Kolmogorov-Smirnov tests, asserted and printed as one table.

    Parameters
    ----------
    tests : mapping of str to (sample, law)
        Each key names a test. ``law`` is either a callable, the CDF of
        the claimed continuous law (one-sample test of ``sample``), or a
        second sample (two-sample test: both from the same law?).
    rejected : iterable of str
        The keys of the tests that must reject their law (p-value below
        :data:`KS_REJECT_P`). Every other test must not (p-value at
        least :data:`KS_PASS_P`). The generators are seeded, so each
        p-value is a fixed number; the bounds only catch a change of
        the sampler.

    Raises
    ------
    AssertionError
        Naming every test whose outcome is not the expected one.

    The table has the test, the sample size ``n``, the statistic ``D``
    (the largest gap between the two CDFs) and the p-value, to three
    significant digits.
    """
    from scipy import stats

    if not tests:
        raise ValueError("tests is empty: nothing to test")
    rejected = set(rejected)
    unknown = rejected - set(tests)
    if unknown:
        raise ValueError(f"rejected names no test: {sorted(unknown)}")
    rows, failed = [], []
    for label, (sample, law) in tests.items():
        sample = np.asarray(sample).ravel()
        if callable(law):
            result = stats.kstest(sample, law)
        else:
            result = stats.ks_2samp(sample, np.asarray(law).ravel())
        p = float(result.pvalue)
        reject = label in rejected
        if (p >= KS_REJECT_P) if reject else (p < KS_PASS_P):
            expected = "rejection" if reject else "no rejection"
            failed.append(f"{label}: p = {p:.3g}, expected {expected}")
        rows.append((label, str(len(sample)), f"{result.statistic:.3g}",
                     _p_text(p)))
    if failed:
        raise AssertionError(
            "unexpected test outcomes:\n" + "\n".join(failed)
        )
    header = ("test", "n", "D", "p")
    widths = [max(len(h), *(len(row[k]) for row in rows))
              for k, h in enumerate(header)]
    lines = [
        "  ".join(
            cell.ljust(widths[0]) if k == 0 else cell.rjust(widths[k])
            for k, cell in enumerate(row)
        )
        for row in (header, *rows)
    ]
    print("\n".join(lines))


def api_link(name: str) -> str:
    """MyST link to the API appendix entry of ``rot3d.<name>``.

    The role follows the object: ``py:class``, ``py:exc`` (exceptions
    and warnings), ``py:func`` (callables) or ``py:data``. Raises
    ``AttributeError`` for a name that ``rot3d`` does not export.
    """
    import rot3d

    obj = getattr(rot3d, name)
    if isinstance(obj, type) and issubclass(obj, BaseException):
        role = "py:exc"
    elif isinstance(obj, type):
        role = "py:class"
    else:
        role = "py:func" if callable(obj) else "py:data"
    return f"{{{role}}}`{name} <rot3d.{name}>`"


def linked(expr: str) -> str:
    """MyST for a Python expression, each ``rot3d.<name>`` a link.

    The rest of the expression is escaped for Markdown (so ``*``, ``_``
    and brackets print as typed), e.g. ``rot3d.slerp(p, q, t)`` becomes
    ``{py:func}`slerp <rot3d.slerp>`(p, q, t)``. Use it in a cell whose
    output is parsed as MyST (cell metadata
    ``{"mystnb": {"markdown_format": "myst"}}``).
    """
    import re

    pieces = re.split(r"rot3d\.(\w+)", expr)
    special = r"([\\`*_\[\]<>])"  # Markdown's active characters
    return "".join(
        api_link(piece) if k % 2 else re.sub(special, r"\\\1", piece)
        for k, piece in enumerate(pieces)
    )


# --- Chapter 5 and appendix "How rot3d is made fast": benchmarks ---


def benchmark_blocks(path: Any, stop: str = "## Part IV") -> list[Any]:
    """The paragraphs (str, without leading ``#``) and pipe tables
    (``(header, rows)``) of a Markdown file written by ``benchmarks/``,
    up to the first line that starts with ``stop``.

    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "r.md"
    >>> _ = f.write_text("# T\\nMeasured on X.\\n\\n| a | b |\\n"
    ...                  "|---|---|\\n| 1 | 2 |\\n## Part IV\\n")
    >>> benchmark_blocks(f)
    ['T', 'Measured on X.', (['a', 'b'], [['1', '2']])]
    """
    import re
    from pathlib import Path

    blocks: list[Any] = []
    table: list[list[str]] = []
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    ends = [i for i, line in enumerate(lines) if line.startswith(stop)]
    for line in [*lines[: ends[0] if ends else None], ""]:
        if line.startswith("|"):
            cells = [c.strip().replace("\\|", "|") for c in
                     re.split(r"(?<!\\)\|", line.strip().strip("|"))]
            if not all(set(c) <= set("-: ") for c in cells):
                table.append(cells)
            continue
        if table:
            blocks.append((table[0], table[1:]))
            table = []
        if line.strip():
            blocks.append(line.strip().lstrip("#").strip())
    return blocks


def benchmark_tables(
    blocks: Sequence[Any],
) -> list[tuple[list[str], list[list[str]]]]:
    """The tables of :func:`benchmark_blocks`, in order."""
    return [block for block in blocks if isinstance(block, tuple)]


def benchmark_columns(
    data: tuple[list[str], list[list[str]]],
    names: Sequence[tuple[str, str]],
    rows: Any = None,
) -> Any:
    """The columns of a benchmark table named by ``(header, new name)``
    pairs, as a Markdown table; ``rows`` (a predicate on a row) keeps
    some rows.

    >>> benchmark_columns((["op", "x", "y"], [["a", "1", "2"]]),
    ...                   [("op", "operation"), ("y", "Y")]).data
    '| operation | Y |\\n|---|---|\\n| a | 2 |'
    """
    header, body = data
    index = [header.index(name) for name, _ in names]
    kept = [row for row in body if rows is None or rows(row)]
    return table([new for _, new in names],
                 [[row[i] for i in index] for row in kept])


def measured_on(blocks: Sequence[Any]) -> Any:
    """The "Measured ..." sentence of a benchmark file, as a quote."""
    from IPython.display import Markdown

    return Markdown("> " + next(b for b in blocks if isinstance(b, str)
                                and b.startswith("Measured")))
