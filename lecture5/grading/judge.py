"""Grade cells run in the grader: the student's names become proxies of the kernel.

nbgrader scores a code grade cell by its outputs: an error is 0, anything else full
points. The grader (:class:`~lecture5.grading.execute.GradingExecute`) never sends a grade
cell to the student's kernel. It runs the cell's code, as nbgrader restored it from the
master, here, in the grading process, which never runs student code:

* the names the cell imports are imported here, from the master's own import lines;
* every other name the cell takes from the notebook (:func:`grade_cell_specs`) is
  fetched from the kernel in one request (:func:`fetch`): a value arrives as plain data
  (:mod:`lecture5.grading.wire`), a function as a :class:`KernelFunction`, whose calls run
  in the kernel with plain-data arguments, one timeout per request;
* the cell's outcome (what it printed, or its failure and message) becomes its outputs.

So an answer cell can change only what its own kernel hands back. The hidden tests and
the self-checks of grade cells judge that data with code the kernel never sees.
"""

from __future__ import annotations

import ast
import builtins
import contextlib
import io
import time
from typing import Callable

import numpy as np

from ..notebook import GRADE, cells, python_source
from . import wire
from .hidden import split_call

__all__ = ["KernelFunction", "KernelError", "StudentError", "fetch", "run_grade_cell",
           "grade_cell_specs", "cell_bindings", "library_name"]

#: Exceptions a student function may raise that keep their type in the grader.
_KEEP = {name: getattr(builtins, name) for name in dir(builtins)
         if isinstance(getattr(builtins, name), type) and issubclass(getattr(builtins, name), Exception)
         and name not in ("SystemExit", "KeyboardInterrupt", "GeneratorExit")}


class KernelError(RuntimeError):
    """The kernel did not answer a grading request (died, timed out, or sent no plain data)."""


class StudentError(Exception):
    """A student function raised an exception whose type is not a builtin one."""


def _exception(error: dict) -> Exception:
    kind = str(error.get("type", "Exception"))[:100]
    message = str(error.get("message", ""))[:2000]
    if kind == "KeyboardInterrupt":
        return TimeoutError("the call was interrupted: it ran longer than the time limit")
    cls = _KEEP.get(kind)
    if cls is not None:
        try:
            return cls(message)
        except Exception:  # noqa: BLE001 - a builtin that wants other arguments
            pass
    return StudentError(f"{kind}: {message}")


def library_name(obj) -> str | None:
    """``"module:qualname"`` of a function of the course library (which the kernel looks up), else None."""
    mod = getattr(obj, "__module__", None) or ""
    qual = getattr(obj, "__qualname__", None) or ""
    if not (isinstance(mod, str) and mod.startswith("lecture5.") and qual and "<" not in qual):
        return None
    return f"{mod}:{qual}"


class KernelFunction:
    """A student's function, called in the kernel. ``f(*args, **kwargs)`` is one request.

    :meth:`calls` sends many calls in one request; :meth:`spied` also asks which course
    functions ran; :meth:`substitute` returns a proxy whose calls see other course
    functions under names of the function's globals.
    """

    #: What the self-checks and ``hidden.calls`` look for (they may not import this module):
    #: a proxy whose :meth:`calls` sends a whole batch in one round trip.
    l5_batches_calls = True

    def __init__(self, name: str, request: Callable[[dict], dict], substitute: dict | None = None):
        self.__name__ = self.name = name
        self._request = request
        self._substitute = dict(substitute or {})

    def __repr__(self):
        return f"<student function {self.name}>"

    def __call__(self, *args, **kwargs):
        (result,) = self.calls([(args, kwargs)])
        return result

    def substitute(self, mapping: dict) -> "KernelFunction":
        names = {}
        for key, func in mapping.items():
            lib = library_name(func)
            if lib is None:
                raise TypeError(f"only course functions can be substituted, not {func!r}")
            names[key] = lib
        return KernelFunction(self.name, self._request, {**self._substitute, **names})

    def __l5_substitute__(self, mapping):
        return self.substitute(mapping)

    def __l5_spied__(self, arglist, *, modules=("lecture5",), allowed=()):
        return self.spied(arglist, modules=modules, allowed=allowed)

    def calls(self, arglist, *, errors: str = "raise"):
        """Results of ``self(*args, **kwargs)`` for each ``args`` (or ``(args, kwargs)``) of ``arglist``.

        With ``errors="keep"`` an exception is returned in its result's place.
        """
        results, _ = self._send(arglist, spy=None, errors=errors)
        return results

    def spied(self, arglist, *, modules=("lecture5",), allowed=()):
        """``(results, names)``: the results, and the course functions the calls entered.

        Raises :class:`KernelError` if the kernel's reply has no plausible list of names.
        """
        return self._send(arglist, spy={"modules": list(modules), "allowed": list(allowed)}, errors="raise")

    def _send(self, arglist, spy, errors):
        memo, objects, calls = {}, [], []
        enc = dict(memo=memo, objects=objects, library=library_name, kernel_functions=_proxy_name)
        for item in arglist:
            args, kwargs = split_call(item)
            calls.append({"args": wire.encode(tuple(args), **enc),
                          "kwargs": [[str(k), wire.encode(v, **enc)] for k, v in kwargs.items()]})
        request = {"op": "call", "target": self.name, "calls": calls, "substitute": self._substitute}
        if spy is not None:
            request["spy"] = spy
        reply = self._request(request)
        if reply.get("missing"):
            raise NameError(f"name {self.name!r} is not defined in the notebook")
        raw = reply.get("results")
        if not isinstance(raw, list) or len(raw) > len(calls):
            raise KernelError(f"the kernel sent no results for {self.name}")
        results = []
        for entry in raw:
            if not isinstance(entry, dict):
                raise KernelError(f"the kernel sent a malformed result for {self.name}")
            if "error" in entry:
                exc = _exception(entry["error"] if isinstance(entry["error"], dict) else {})
                if errors == "raise":
                    _write_back(objects, memo, reply.get("after"))
                    raise exc
                results.append(exc)
                continue
            results.append(wire.decode(entry.get("value"), trusted=False, resolve=self._resolve,
                                       name=f"what {self.name} returned"))
        if len(results) < len(calls):
            raise KernelError(f"the kernel answered {len(results)} of {len(calls)} calls of {self.name}")
        _write_back(objects, memo, reply.get("after"))
        if spy is None:
            return results, None
        names = reply.get("library")
        if not (isinstance(names, list) and all(isinstance(n, str) for n in names)):
            raise KernelError(f"the kernel did not report which course code {self.name} ran")
        return results, names

    def _resolve(self, tag, name):
        return KernelFunction(name, self._request) if tag == "$fn" else None


def _proxy_name(obj):
    return obj.name if isinstance(obj, KernelFunction) else None


def _write_back(objects, memo, after) -> None:
    """Put the kernel's view of the request's arrays, lists and generators after the calls into ours."""
    if not isinstance(after, dict):
        return
    for key, data in after.items():
        try:
            index = int(key)
            obj = objects[index] if 0 <= index < len(objects) else None
            if obj is None:
                continue
            new = wire.decode(data, trusted=False)
            if isinstance(obj, np.ndarray) and isinstance(new, np.ndarray):
                if new.shape != obj.shape:
                    raise AssertionError("the function changed the shape of an array it was given")
                if not np.array_equal(new, obj, equal_nan=obj.dtype.kind in "fc"):
                    obj[...] = new
            elif isinstance(obj, list) and isinstance(new, list):
                if new != obj:
                    obj[:] = new
            elif isinstance(obj, np.random.Generator) and isinstance(new, np.random.Generator):
                obj.bit_generator.state = new.bit_generator.state
        except AssertionError:
            raise
        except Exception:  # noqa: BLE001 - an argument the kernel describes oddly stays as it was
            continue


def fetch(names, request: Callable[[dict], dict]) -> dict:
    """The student's ``names`` from the kernel: plain values, and proxies of functions; missing names left out."""
    if not names:
        return {}
    reply = request({"op": "fetch", "names": list(names)})
    found = reply.get("names")
    if not isinstance(found, dict):
        raise KernelError("the kernel did not hand over the notebook's names")
    out = {}
    for name in names:
        entry = found.get(name)
        if not isinstance(entry, dict) or entry.get("missing") or "value" not in entry:
            continue
        out[name] = wire.decode(entry["value"], trusted=False, name=name,
                                resolve=lambda tag, fn: KernelFunction(fn, request))
    return out


# --------------------------------------------------------------------------- running a grade cell

class CellResult:
    """What a grade cell did in the grader: its printed text, and its failure if any."""

    def __init__(self, stdout: str, stderr: str, error: BaseException | None, seconds: float):
        self.stdout, self.stderr, self.error, self.seconds = stdout, stderr, error, seconds

    def outputs(self) -> list[dict]:
        outs = []
        if self.stdout:
            outs.append({"output_type": "stream", "name": "stdout", "text": self.stdout})
        if self.stderr:
            outs.append({"output_type": "stream", "name": "stderr", "text": self.stderr})
        if self.error is not None:
            ename = type(self.error).__name__
            evalue = str(self.error)
            outs.append({"output_type": "error", "ename": ename, "evalue": evalue,
                         "traceback": [f"\x1b[0;31m{ename}\x1b[0m: {evalue}" if evalue else ename]})
        return outs


def run_grade_cell(source: str, imports: list[str], student: dict, label: str, fatal=()) -> CellResult:
    """Run a grade cell's ``source`` here, with the master's ``imports`` and the ``student``'s names.

    The namespace is new for every cell: the real builtins, the import lines done here,
    then the student's values and function proxies. The traceback of a failure names only
    the exception and its message, never a line of the test. Exceptions of a type in
    ``fatal`` (a dead kernel) propagate.
    """
    ns = {"__builtins__": builtins, "__name__": "__lecture5_grade_cell__"}
    out, err = io.StringIO(), io.StringIO()
    started = time.monotonic()
    error = None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            for line in imports:
                exec(compile(line, f"<imports of {label}>", "exec"), ns)  # noqa: S102 - the master's own lines
            ns.update(student)
            exec(compile(python_source(source), f"<grade cell {label}>", "exec"), ns)  # noqa: S102
        except fatal:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure is the cell's failure
            error = exc
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - SystemExit and the like from test code
            error = RuntimeError(f"the grade cell stopped: {type(exc).__name__}")
    return CellResult(out.getvalue(), err.getvalue(), error, time.monotonic() - started)


# --------------------------------------------------------------------------- what a grade cell takes

def cell_bindings(source: str) -> dict[str, str | None]:
    """The names a cell binds at its top level: ``name -> import line`` (or None for other bindings).

    Examples
    --------
    >>> cell_bindings("import numpy as np\\nfrom lecture5.checks import ch05\\nx, y = 1, 2\\ndef f(): z = 3")
    {'np': 'import numpy as np', 'ch05': 'from lecture5.checks import ch05', 'x': None, 'y': None, 'f': None}
    """
    try:
        tree = ast.parse(python_source(source))
    except SyntaxError:
        return {}
    out: dict[str, str | None] = {}
    for node in _top_level(tree.body):
        if isinstance(node, ast.Import):
            for alias in node.names:
                out[alias.asname or alias.name.split(".")[0]] = ast.unparse(ast.Import([alias]))
        elif isinstance(node, ast.ImportFrom):
            for alias in node.names:
                if alias.name != "*":
                    out[alias.asname or alias.name] = ast.unparse(
                        ast.ImportFrom(node.module, [alias], node.level))
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out[node.name] = None
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out[node.id] = None
    return out


def _top_level(body):
    """Every node of a module body, without descending into functions, classes and lambdas."""
    stack = list(reversed(body))
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda,
                             ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
            continue
        stack.extend(reversed(list(ast.iter_child_nodes(node))))


def _loads(source: str) -> list[str]:
    try:
        tree = ast.parse(python_source(source))
    except SyntaxError:
        return []
    return sorted({n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)})


def _spec_of(source: str, bound: dict) -> dict:
    imports, imported, names = [], [], []
    for name in _loads(source):
        if name not in bound:
            continue
        if bound[name] is None:
            names.append(name)
            continue
        imported.append(name)
        if bound[name] not in imports:
            imports.append(bound[name])
    return {"imports": imports, "imported": imported, "names": names}


def grade_cell_specs(nb: dict) -> dict[str, dict]:
    """For each grade cell of a master, by grade id: the imports it does again, the names it fetches.

    A name the grade cell uses is taken from the latest cell before it that binds it:
    the master's own import line if that cell imports it, the student's value otherwise.
    Names no earlier cell binds (builtins, the cell's own) are not taken from the notebook.

    Examples
    --------
    >>> nb = {"cells": [
    ...     {"cell_type": "code", "metadata": {}, "source": "import numpy as np\\nfrom lecture5.checks import ch03"},
    ...     {"cell_type": "code", "metadata": {}, "source": "G = 0.5"},
    ...     {"cell_type": "code", "source": "ch03.check(G)\\nassert np.isclose(G, _x)",
    ...      "metadata": {"nbgrader": {"grade": True, "solution": False, "grade_id": "t", "points": 1}}}]}
    >>> grade_cell_specs(nb)["t"]
    {'imports': ['from lecture5.checks import ch03', 'import numpy as np'], 'imported': ['ch03', 'np'], 'names': ['G']}
    """
    bound: dict[str, str | None] = {}
    specs = {}
    for index, cell in enumerate(cells(nb)):
        if cell.cell_type != "code":
            continue
        if cell.role == GRADE:
            specs[cell.label(index)] = _spec_of(cell.source, bound)
        else:
            bound.update(cell_bindings(cell.source))
    return specs
