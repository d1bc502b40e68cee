"""How many NumPy calls each rot3d operation makes, and the time floor that implies.

Run from the repository root::

    python benchmarks/call_counts.py            # -> benchmarks/results/call_counts.{md,json}
    python benchmarks/call_counts.py --ops quat_to_matrix,multiply --no-write

For every operation of ``benchmarks/run.py`` (the rot3d entry; the same inputs) at
N = 1 (a batch of one, shape (1, 4), ...) and N = 100, one call is made under counters
(after a warm-up call), and the rot3d and scipy entries are timed as ``run.py`` times
them (round-robin, paired). The **floor** is the count times the measured cost of one
small NumPy call, ``np.add(a, b, out=c)`` on two 100-element arrays: the time that the
calls alone take, however little each computes. Where the floor is above 1.5 times
scipy's time, no rearrangement of the same calls reaches 1.5x scipy; fewer calls are
needed.

What is counted (only calls made directly from code in a ``rot3d`` module; what NumPy
does inside a call is part of that call):

- **NumPy functions and methods**: C functions of the ``numpy`` namespace (``np.empty``,
  ``np.asarray``, ...), methods of arrays, NumPy scalars and ufuncs (``a.reshape``,
  ``np.add.reduce``) -- ``sys.setprofile`` ``c_call`` events; Python functions of NumPy
  (``np.errstate``'s ``__init__``/``__enter__``/``__exit__``, ...) -- ``call`` events;
  ufuncs (``np.multiply``, also under rot3d's own names such as ``_mul``) and the
  ``__array_function__`` dispatchers (``np.concatenate``, ``np.dot``, ``np.linalg.det``,
  ...), which ``sys.setprofile`` does not see: while counting, these objects in the
  ``numpy`` and ``numpy.linalg`` namespaces and in the globals of the rot3d modules are
  replaced by counting proxies (a ufunc kept elsewhere, e.g. in a tuple, is missed).
- **Array operators and indexing**: ``a * b``, ``-a``, ``a < b``, ``a[..., 0]``,
  ``a[i] = x`` where an operand (for indexing: the container) is an ndarray -- the
  opcodes BINARY_OP, UNARY_*, COMPARE_OP, BINARY_SUBSCR and STORE_SUBSCR of rot3d's
  frames, traced with ``sys.settrace`` (``f_trace_opcodes``) and the operand types read
  from the frame's value stack (CPython 3.11 only; elsewhere this column is "-" and not
  in the total). Indexing costs a fraction of a ufunc call (about 0.1-0.3 us), so the
  floor, which prices every call as one ``np.add``, overstates its share.

Not counted: attribute reads (``a.shape``), Python arithmetic, calls of Python
functions of rot3d itself. Nothing here asserts anything.
"""

from __future__ import annotations

import argparse
import collections
import ctypes
import dis
import json
import statistics
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

# run.py re-executes the process without OpenBLAS overrides (as for the main benchmark)
# and provides the operations, their inputs and the round-robin timer.
import run as bench  # noqa: E402

import rot3d  # noqa: E402

_RESULTS = Path(__file__).resolve().parent / "results"

# ----------------------------------------------------------------------------- counters

_counts: collections.Counter | None = None  # None: not counting


def _in_rot3d(frame: Any) -> bool:
    name = frame.f_globals.get("__name__", "")
    return name == "rot3d" or name.startswith("rot3d.")


def _in_numpy(frame: Any) -> bool:
    name = frame.f_globals.get("__name__", "")
    return name == "numpy" or name.startswith("numpy.")


class _Counted:
    """A stand-in for a ufunc or an ``__array_function__`` dispatcher that counts the calls
    made from rot3d code."""

    __slots__ = ("_fn", "_name")

    def __init__(self, fn: Any, name: str) -> None:
        self._fn = fn
        self._name = name

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if _counts is not None and _in_rot3d(sys._getframe(1)):
            _counts["call " + self._name] += 1
        return self._fn(*args, **kwargs)

    def __getattr__(self, attr: str) -> Any:
        value = getattr(self._fn, attr)
        if attr in ("reduce", "accumulate", "outer", "at", "reduceat"):
            return _Counted(value, f"{self._name}.{attr}")
        return value


def _wrappable(obj: Any) -> bool:
    return isinstance(obj, np.ufunc) or type(obj).__name__ == "_ArrayFunctionDispatcher"


def _install_proxies() -> list[tuple[Any, str, Any]]:
    """Replace ufuncs and dispatchers by counting proxies; returns what to restore."""
    saved = []
    namespaces = [np, np.linalg] + [m for name, m in sorted(sys.modules.items())
                                    if name == "rot3d" or name.startswith("rot3d.")]
    for ns in namespaces:
        for attr, value in list(vars(ns).items()):
            if _wrappable(value):
                saved.append((ns, attr, value))
                setattr(ns, attr, _Counted(value, getattr(value, "__name__", attr)))
    return saved


def _restore(saved: list[tuple[Any, str, Any]]) -> None:
    for ns, attr, value in reversed(saved):
        setattr(ns, attr, value)


_inside: list[Any] = []  # the counted C calls in progress (their Python callees are theirs)


def _profile(frame: Any, event: str, arg: Any) -> None:
    if _counts is None:
        return
    if event == "c_call":
        if not _in_rot3d(frame) or _inside:
            return
        owner = getattr(arg, "__self__", None)
        module = getattr(arg, "__module__", None) or ""
        if (isinstance(owner, (np.ndarray, np.generic, np.ufunc))
                or module == "numpy" or module.startswith("numpy.")):
            _counts["call " + getattr(arg, "__qualname__", repr(arg))] += 1
            _inside.append(arg)
    elif event in ("c_return", "c_exception"):
        if _inside and _inside[-1] is arg and _in_rot3d(frame):
            _inside.pop()
    elif event == "call" and not _inside:
        back = frame.f_back
        if _in_numpy(frame) and back is not None and _in_rot3d(back):
            _counts["call " + frame.f_code.co_qualname] += 1


# Operators and indexing: opcodes of rot3d frames and the types of their operands.

_OPS = {dis.opmap[name]: (name, k) for name, k in (
    ("BINARY_OP", 2), ("COMPARE_OP", 2), ("UNARY_NEGATIVE", 1), ("UNARY_INVERT", 1),
    ("UNARY_POSITIVE", 1), ("BINARY_SUBSCR", 2), ("STORE_SUBSCR", 3)) if name in dis.opmap}
# for indexing only the container counts: TOS1 of BINARY_SUBSCR and of STORE_SUBSCR
_CONTAINER = {"BINARY_SUBSCR": 1, "STORE_SUBSCR": 1}

# CPython 3.11: PyFrameObject.f_frame at offset 24; in _PyInterpreterFrame f_code at 32,
# stacktop (int) at 64, localsplus at 72. Checked on a known frame before use.
_F_FRAME, _F_CODE, _STACKTOP, _LOCALSPLUS = 24, 32, 64, 72


def _stack(frame: Any, k: int) -> list[Any] | None:
    """The top ``k`` objects of a frame's value stack (TOS first), or None."""
    iframe = ctypes.c_void_p.from_address(id(frame) + _F_FRAME).value
    if not iframe or ctypes.c_void_p.from_address(iframe + _F_CODE).value != id(frame.f_code):
        return None
    top = ctypes.c_int.from_address(iframe + _STACKTOP).value
    out = []
    for i in range(k):
        slot = ctypes.c_void_p.from_address(iframe + _LOCALSPLUS + 8 * (top - 1 - i)).value
        if not slot:
            return None
        out.append(ctypes.cast(slot, ctypes.py_object).value)
    return out


def _local_trace(frame: Any, event: str, arg: Any) -> Any:
    if event == "opcode" and _counts is not None:
        op = _OPS.get(frame.f_code.co_code[frame.f_lasti])
        if op is not None:
            name, k = op
            values = _stack(frame, k)
            if values is not None:
                if name in _CONTAINER:
                    values = [values[_CONTAINER[name]]]
                if any(isinstance(v, np.ndarray) for v in values):
                    _counts["op " + name] += 1
    return _local_trace


def _global_trace(frame: Any, event: str, arg: Any) -> Any:
    if event == "call" and _in_rot3d(frame):
        frame.f_trace_opcodes = True
        return _local_trace
    return None


def _probe() -> tuple[np.ndarray, np.ndarray]:
    # five array operations: *, -, [0], [1] = ..., <; and one Python product
    a = np.ones(3)
    b = a * a
    c = -b
    c[1] = a[0] * 2.0
    return c < b, b


def operators_supported() -> bool:
    """Whether the value-stack reading works here (checked on ``_probe``)."""
    global _counts
    if sys.implementation.name != "cpython" or sys.version_info[:2] != (3, 11):
        return False
    _counts = collections.Counter()

    def trace(frame: Any, event: str, arg: Any) -> Any:
        if event == "call" and frame.f_code is _probe.__code__:
            frame.f_trace_opcodes = True
            return _local_trace
        return None

    sys.settrace(trace)
    try:
        _probe()
    finally:
        sys.settrace(None)
        found, _counts = _counts, None
    return sum(found.values()) == 5


def count_calls(fn: Any, operators: bool) -> collections.Counter:
    """The NumPy calls (and, with ``operators``, array operators) of one call of ``fn``."""
    global _counts
    fn()  # warm-up: lazy imports, caches
    saved = _install_proxies()
    _counts = collections.Counter()
    sys.setprofile(_profile)
    if operators:
        sys.settrace(_global_trace)
    try:
        fn()
    finally:
        sys.settrace(None)
        sys.setprofile(None)
        found, _counts = _counts, None
        _inside.clear()
        _restore(saved)
    return found


def unit_calls() -> dict[str, Any]:
    """The two priced units, timed with the operations (same rounds, same load):
    ``np.add(a, b, out=c)`` on 100-element float64 arrays ("call": the price of every
    function call and array operator) and the view ``m[:, 0]`` of a (100, 4) array
    ("index": the price of indexing)."""
    a, b, c = np.ones(100), np.ones(100), np.empty(100)
    m = np.ones((100, 4))
    return {"call": lambda: np.add(a, b, out=c), "index": lambda: m[:, 0]}


_INDEXING = ("op BINARY_SUBSCR", "op STORE_SUBSCR")


# ----------------------------------------------------------------------------- running


def run(args: argparse.Namespace) -> dict:
    mods = {name: bench._load(module) for name, module in bench.PEERS.items()}
    ops = bench._operations({"scipy": mods["scipy"]})  # rot3d and scipy entries only
    if args.ops:
        wanted = set(args.ops.split(","))
        ops = [op for op in ops if op.key in wanted]
    operators = operators_supported()
    costs: dict[str, list[float]] = {"call": [], "index": []}
    rows = []
    for op in ops:
        row: dict[str, Any] = {"op": op.key, "title": op.title}
        for n in args.sizes:
            data = bench.make_data(n, batch=True)
            impls = {i.name: i for i in op.impls if i.name in ("rot3d", "scipy")}
            data.extra["rng"] = np.random.default_rng(7)
            found = count_calls(impls["rot3d"].make(data), operators)
            calls = sum(v for k, v in found.items() if k.startswith("call "))
            index = sum(found[k] for k in _INDEXING) if operators else None
            opers = (sum(v for k, v in found.items() if k.startswith("op ")) - index
                     if operators else None)
            fns = {}
            for name, impl in impls.items():
                data.extra["rng"] = np.random.default_rng(7)
                fns[name] = impl.make(data)
            fns.update(unit_calls())
            samples = bench.time_round_robin(fns, args.repeats, args.target)
            times = {k: statistics.median(v) for k, v in samples.items()}
            cost = {k: times.pop(k) for k in ("call", "index")}
            for k, v in cost.items():
                costs[k].append(v)
            total = calls + (opers or 0) + (index or 0)
            row[str(n)] = {"calls": calls, "operators": opers, "indexing": index,
                           "total": total, "times": times,
                           "floor": (calls + (opers or 0)) * cost["call"]
                           + (index or 0) * cost["index"], "unit_seconds": cost,
                           "detail": dict(found.most_common())}
        rows.append(row)
        print(_line(row, args.sizes), flush=True)
    return {"machine": {"cpu": bench._cpu_name(), "python": sys.version.split()[0],
                        "numpy": np.__version__, "rot3d": rot3d.__version__},
            "unit_seconds": {k: statistics.median(v) for k, v in costs.items()},
            "operators_counted": operators,
            "sizes": args.sizes, "rows": rows,
            "command": " ".join(["python", "benchmarks/call_counts.py", *sys.argv[1:]])}


def _us(seconds: float | None) -> str:
    return "-" if seconds is None else f"{seconds * 1e6:.1f}"


def _pair(row: dict, sizes: list[int], get: Any) -> str:
    return " / ".join(get(row[str(n)]) for n in sizes)


def _calls_text(cell: dict) -> str:
    if cell["operators"] is None:
        return f"{cell['calls']}"
    return f"{cell['total']} ({cell['indexing']})"


def _line(row: dict, sizes: list[int]) -> str:
    return (f"{row['title']:46s} calls " + _pair(row, sizes, _calls_text)
            + "; floor/rot3d/scipy us " + _pair(row, sizes, lambda c: "/".join(
                _us(x) for x in (c["floor"], c["times"].get("rot3d"),
                                 c["times"].get("scipy")))))


def markdown(report: dict) -> str:
    sizes = report["sizes"]
    label = " / ".join("1 (batch)" if n == 1 else bench._n_label(n) for n in sizes)
    cost = report["unit_seconds"]
    lines = [
        "# NumPy calls per rot3d operation and the floor they imply", "",
        f"Measured on {report['machine']['cpu']}, Python {report['machine']['python']}, "
        f"numpy {report['machine']['numpy']}, rot3d {report['machine']['rot3d']}. "
        f"Command: {report['command']}.", "",
        "Calls: the NumPy calls made directly by rot3d's code for one call of the "
        "operation: NumPy functions, ufuncs, array methods and array operators such as "
        "`a * b`"
        + (", and indexing of arrays such as `a[..., 0]` (their number in parentheses)"
           if report["operators_counted"] else
           " (operators and indexing not counted on this Python)")
        + "; what is counted is listed in the docstring of `benchmarks/call_counts.py`. "
        "Floor: each call and operator priced at the time of one `np.add(a, b, out=c)` "
        "on 100-element arrays, each indexing at the time of `m[:, 0]` on a (100, 4) "
        "array, both timed in the same rounds as the operation (median over the table: "
        f"{cost['call'] * 1e6:.2f} us and {cost['index'] * 1e6:.2f} us): the time the "
        "calls take however little each computes. rot3d and scipy: median times as "
        "`benchmarks/run.py` measures them (round-robin, this run). Each cell gives "
        f"N = {label}.", "",
        f"| operation | calls (N = {label}) | floor us | rot3d us | scipy us | "
        "floor / scipy |",
        "|---|---|---|---|---|---|",
    ]
    for row in report["rows"]:
        lines.append(
            f"| {row['title']} | {_pair(row, sizes, _calls_text)} | "
            f"{_pair(row, sizes, lambda c: _us(c['floor']))} | "
            f"{_pair(row, sizes, lambda c: _us(c['times'].get('rot3d')))} | "
            f"{_pair(row, sizes, lambda c: _us(c['times'].get('scipy')))} | "
            + _pair(row, sizes, lambda c: f"{c['floor'] / c['times']['scipy']:.2f}"
                    if c["times"].get("scipy") else "-") + " |")
    lines += ["", "Where floor / scipy is above 1.5, the operation cannot be within 1.5x of "
              "scipy with this many NumPy calls, however each is arranged; below it, the "
              "difference between rot3d's time and the floor is the rest (the work on the "
              "data, Python code, calls priced above one np.add)."]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ops", default="", help="comma-separated operation keys of run.py")
    parser.add_argument("--sizes", type=lambda s: [int(float(x)) for x in s.split(",")],
                        default=[1, 100], help="batch sizes (default 1,100)")
    parser.add_argument("--repeats", type=int, default=7, help="timing rounds")
    parser.add_argument("--target", type=float, default=0.01, help="seconds per sample")
    parser.add_argument("--out", default=None, help="output stem (default results/call_counts)")
    parser.add_argument("--no-write", action="store_true", help="print only")
    args = parser.parse_args(argv)
    report = run(args)
    md = markdown(report)
    print()
    print(md)
    if not args.no_write:
        stem = Path(args.out) if args.out else _RESULTS / "call_counts"
        stem.parent.mkdir(parents=True, exist_ok=True)
        stem.with_suffix(".md").write_text(md)
        stem.with_suffix(".json").write_text(json.dumps(report, indent=1))
        print(f"wrote {stem.with_suffix('.md')} and {stem.with_suffix('.json')}")


if __name__ == "__main__":
    main()
