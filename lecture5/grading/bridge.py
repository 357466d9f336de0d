"""The kernel's half of grading: hand the grader a student's values, and call a student's functions.

Under ``lecture5-grade`` no hidden test runs in a student's kernel. At a grade cell the
grader runs the cell's code in its own process, and the student names that code uses
become proxies there (:mod:`lecture5.grading.judge`). Each proxy talks to this module,
out of band, through one ``user_expressions`` entry of an empty execute request::

    __import__("lecture5.grading.bridge", fromlist=["serve"]).serve('<JSON request>')

and gets JSON text back, as the ``text/plain`` form of the value (:mod:`lecture5.grading.wire`:
plain data only). Two requests:

* ``{"op": "fetch", "names": [...]}``: for each name, its value as plain data, ``{"$fn": name}``
  if it is callable (a function, a lambda, a class instance with ``__call__``), or
  ``{"missing": true}``;
* ``{"op": "call", "target": name, "calls": [{"args": [...], "kwargs": {...}}, ...], "spy": {...},
  "substitute": {...}}``: each call in turn, in this kernel, with the arguments rebuilt
  from plain data (one object per ``$def``, so a generator shared by many calls is one
  generator here too); for each call its result or its exception (type and message) as
  plain data; then the state of every array, list and generator of the request after the
  calls (the grader sees what the function did to its inputs); with ``spy`` the names of
  the course-library functions (``lecture5``, the self-checks included) the calls entered,
  on every thread; with ``substitute``, names in the function's globals are bound to
  course functions for the duration of the calls (so that a test of ``policy_evaluation``
  sweeps with a correct backup).

This module trusts nothing and protects nothing: it runs in the student's process, which
the student controls. Whatever it answers is only what the student's own code could
have answered; the grader judges it as data.
"""

from __future__ import annotations

import contextlib
import importlib
import sys
import traceback

from .. import _spy
from . import wire

__all__ = ["serve", "EXPRESSION"]

#: The expression the grader sends; ``{request}`` is a Python string literal of the JSON request.
EXPRESSION = "__import__('lecture5.grading.bridge', fromlist=['serve']).serve({request})"

def _namespace() -> dict:
    try:
        from IPython import get_ipython

        shell = get_ipython()
    except ImportError:
        shell = None
    if shell is None:
        return sys.modules["__main__"].__dict__
    return shell.user_ns


def _resolve_library(name: str):
    module, _, attr = name.partition(":")
    if not module.startswith("lecture5") or not attr:
        raise wire.WireError(f"{name!r} is not a course function")
    obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


def _resolver(ns):
    def resolve(tag, name):
        if tag == "$lib":
            return _resolve_library(name)
        if tag == "$kfn":
            if name not in ns:
                raise NameError(f"name {name!r} is not defined")
            return ns[name]
        raise wire.WireError(tag)
    return resolve


def _describe(value, name):
    return wire.encode(value, functions=lambda obj: {"$fn": name})


def _fetch(request, ns):
    out = {}
    for name in request.get("names", []):
        if name not in ns:
            out[name] = {"missing": True}
            continue
        value = ns[name]
        try:
            out[name] = {"value": _describe(value, name)}
        except Exception as exc:  # noqa: BLE001 - a value that cannot cross is described, not fatal
            out[name] = {"value": {"$opaque": f"{type(value).__name__} ({type(exc).__name__})"}}
    return out


def _error(exc: BaseException) -> dict:
    return {"type": type(exc).__name__, "message": str(exc)[:2000],
            "where": "".join(traceback.format_exception_only(type(exc), exc))[-2000:]}


def _call(request, ns):
    resolve = _resolver(ns)
    target = request.get("target")
    if target not in ns:
        return {"missing": True}
    func = ns[target]
    table: dict = {}
    calls = []
    for spec in request.get("calls", []):
        args = wire.decode(spec.get("args", {"$t": []}), trusted=True, table=table, resolve=resolve)
        kwargs = {str(k): wire.decode(v, trusted=True, table=table, resolve=resolve)
                  for k, v in spec.get("kwargs", [])}
        calls.append((tuple(args), kwargs))
    substitute = {k: _resolve_library(v) for k, v in (request.get("substitute") or {}).items()}
    spy = request.get("spy") if isinstance(request.get("spy"), dict) else None
    saved = {}
    scope = getattr(func, "__globals__", None)
    if scope is None:
        scope = getattr(getattr(func, "__call__", None), "__globals__", None)
    if substitute and scope is None:
        scope = ns
    with contextlib.ExitStack() as stack:
        for key, value in substitute.items():
            saved[key] = scope.get(key, _MISSING)
            scope[key] = value
            stack.enter_context(_spy.exempt(value))
        try:
            results, seen = _run_calls(func, calls, spy)
        finally:
            for key, value in saved.items():
                if value is _MISSING:
                    scope.pop(key, None)
                else:
                    scope[key] = value
    after = {}
    for index, obj in table.items():
        try:
            if isinstance(obj, (list,)) or type(obj).__name__ in ("ndarray", "Generator"):
                after[str(index)] = _describe(obj, "an argument")
        except Exception:  # noqa: BLE001
            pass
    reply = {"results": results, "after": after}
    if spy is not None:
        reply["library"] = sorted(seen)
    return reply


_MISSING = object()


def _run_calls(func, calls, spy):
    """Each call in turn: its result or its exception as plain data; with ``spy``, the course functions seen."""
    results, seen = [], set()
    for args, kwargs in calls:
        try:
            if spy is not None:
                result, names = _spy.library_calls(func, *args, modules=tuple(spy.get("modules", ())),
                                                   allowed=tuple(spy.get("allowed", ())), **kwargs)
                seen.update(names)
            else:
                result = func(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - the student's exception is the answer
            results.append({"error": _error(exc)})
            if isinstance(exc, KeyboardInterrupt):
                break
            continue
        try:
            results.append({"value": _describe(result, "the result")})
        except Exception as exc:  # noqa: BLE001
            results.append({"value": {"$opaque": f"{type(result).__name__} ({type(exc).__name__})"}})
    return results, seen


class Reply:
    """A reply whose ``text/plain`` form (what ``user_expressions`` hands back) is its JSON text, unquoted."""

    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text

    def __repr__(self) -> str:
        return self.text


def serve(request_text: str, namespace: dict | None = None) -> Reply:
    """Answer one grader request (JSON text) with JSON text; never raises.

    ``namespace`` defaults to the kernel's user namespace (the notebook's names).
    """
    try:
        request = wire.loads(request_text)
        ns = _namespace() if namespace is None else namespace
        if request.get("op") == "fetch":
            reply = {"names": _fetch(request, ns)}
        elif request.get("op") == "call":
            reply = _call(request, ns)
        else:
            reply = {"fault": f"unknown request {request.get('op')!r}"}
    except BaseException as exc:  # noqa: BLE001
        reply = {"fault": _error(exc)}
    try:
        return Reply(wire.dumps(reply))
    except Exception as exc:  # noqa: BLE001
        return Reply(wire.dumps({"fault": _error(exc)}))
