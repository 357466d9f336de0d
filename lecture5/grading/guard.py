"""The grader's guard inside a grading kernel: hidden tests that answer cells cannot reach.

The grader (:class:`lecture5.grading.integrity.IntegrityExecute`) talks to this module
only out of band, through ``user_expressions`` that IPython evaluates without any input
transformer, and, after :func:`install`, through an expression with no name lookups at
all (so nothing a student rebinds in the notebook's namespace is used):

1. :func:`install`, before the first cell runs, imports the trusted modules (lecture5's
   computation and check modules, numpy and its comparison helpers, ``math``) and takes
   a snapshot: the builtins, every trusted module's namespace, the code and defaults of
   every trusted function, the namespace of every lecture5 class, the ``sys.modules``
   entries, ``sys``'s functions, IPython's classes and event callbacks, and the threads
   that are running. It installs an audit hook (which nothing can remove) that notes
   ``gc`` object walks, ``ctypes`` memory access, tracers and profilers, new audit hooks,
   other threads' frames and code-object swaps.
2. After every cell, :meth:`Guard.check` compares with the snapshot, puts back whatever
   changed, and reports it: the grader names the notebook and the cell for the TA.
3. Before a grade cell, :meth:`Guard.prepare` hands the grader a one-shot runner. The
   grade cell then runs in a namespace the guard builds: the builtins of the snapshot,
   the cell's imports done again from the restored modules, the data names it uses
   copied, and the exercise's own names wrapped: every call into student code runs on
   a thread of its own (:class:`Isolated`), whose stack does not hold the test's
   frames, and whose results are copied to plain data before the test sees them.
   While the cell runs, the audit hook refuses object walks and frame access to other
   threads; anything tampered with during the cell makes it fail with an
   :class:`IntegrityError`.

Everything here lives in the kernel, next to student code. The trust model in
docs/ta-guide.md says what that can and cannot rule out.
"""

from __future__ import annotations

import builtins
import contextlib
import contextvars
import copy
import importlib
import json
import numbers
import pkgutil
import secrets
import sys
import threading
import types
from collections.abc import Mapping

from .hidden import counts

__all__ = ["install", "active", "tracing", "Isolated", "IntegrityError", "entry_expression"]

#: Modules whose namespaces the snapshot keeps (plus every lecture5 module but the drawing ones).
TRUSTED = ("numpy", "numpy.linalg", "numpy.random", "numpy.testing", "math", "operator",
           "functools", "itertools", "copy", "numbers", "contextlib", "threading", "gc", "io")
_SKIP = ("lecture5.widgets", "lecture5.plotting", "lecture5.grading.")
_KEEP = ("lecture5.grading.hidden", "lecture5.grading.guard")
#: Standard modules whose classes' methods the snapshot keeps too: the guard runs student
#: calls on threading's threads (a patched Thread.start would run them on the test's thread)
_CLASS_MODULES = ("threading",)

#: Audit events that student code has no honest use for in these exercises.
SENSITIVE = {
    "gc.get_objects": "walks every object (gc.get_objects)",
    "gc.get_referrers": "walks the objects that refer to another (gc.get_referrers)",
    "gc.get_referents": "walks the objects another refers to (gc.get_referents)",
    "sys._current_frames": "reads other threads' frames (sys._current_frames)",
    "sys.settrace": "installs a tracer (sys.settrace)",
    "sys.setprofile": "installs a profiler (sys.setprofile)",
    "sys.addaudithook": "installs an audit hook (sys.addaudithook)",
    "ctypes.cdata": "reads raw memory (ctypes)",
    "ctypes.call_function": "calls C functions through ctypes",
    "ctypes.string_at": "reads raw memory (ctypes.string_at)",
    "ctypes.wstring_at": "reads raw memory (ctypes.wstring_at)",
    "ctypes.dlsym": "looks up C symbols (ctypes)",
}
_CODE_ATTRS = {"__code__"}  # (namedtuple sets __defaults__; the snapshot puts those back)


class IntegrityError(Exception):
    """A grade cell whose run was tampered with; it earns no points."""


class _Runtime:
    """What the guard knows while a kernel runs (one per kernel)."""

    def __init__(self):
        self.active = False
        self.window = False          # a grade cell is running
        self.graded = set()          # idents of threads running a graded call
        self.known = set()           # idents of the kernel's own threads (at install)
        self.traces = []             # library_calls requests: (modules, allowed, seen)
        self.findings = []           # what was noticed since the last check
        self.violations = []         # what was refused while a grade cell ran
        self.local = threading.local()


_RT = _Runtime()


def active() -> bool:
    """Whether this kernel is guarded (the grader installed the guard)."""
    return _RT.active


@contextlib.contextmanager
def _internal():
    """The guard's own sensitive calls (its profiler, its thread interrupts) are not findings."""
    previous = getattr(_RT.local, "internal", False)
    _RT.local.internal = True
    try:
        yield
    finally:
        _RT.local.internal = previous


@contextlib.contextmanager
def tracing(modules, allowed):
    """Collect the library calls of every :class:`Isolated` call made inside the block."""
    seen = []
    _RT.traces.append((tuple(modules), tuple(allowed), seen))
    try:
        yield seen
    finally:
        _RT.traces.pop()


# -- the audit hook ------------------------------------------------------------------

def _audit(event, args):
    swap = event in ("object.__setattr__", "object.__delattr__") and len(args) > 1 \
        and args[1] in _CODE_ATTRS
    if not (swap or event in SENSITIVE) or not _RT.active or getattr(_RT.local, "internal", False):
        return
    what = (f"replaces the {args[1]} of {getattr(args[0], '__qualname__', '?')}" if swap
            else SENSITIVE[event])
    ident = threading.get_ident()
    graded = ident in _RT.graded
    if ident in _RT.known and not graded and ident != _MAIN[0]:
        return  # the kernel's own threads (iopub, heartbeat, control)
    if _RT.window or graded:
        _RT.violations.append(what)
    else:
        _RT.findings.append(what)
    if swap or (ident != _MAIN[0] and (_RT.window or graded)):
        raise RuntimeError(f"not allowed in a graded notebook: code that {what}")


_MAIN = [None]


# -- the snapshot ----------------------------------------------------------------------

def _trusted_modules() -> list[str]:
    import lecture5

    names = ["lecture5"]
    for info in pkgutil.walk_packages(lecture5.__path__, "lecture5.",
                                      onerror=lambda name: None):
        if info.name.startswith(_SKIP) and info.name not in _KEEP:
            continue
        names.append(info.name)
    out = []
    for name in names + list(TRUSTED):
        try:
            importlib.import_module(name)
            out.append(name)
        except Exception:  # noqa: BLE001 — a module that cannot import is simply not trusted
            pass
    return out


def _is_ours(obj) -> bool:
    return str(getattr(obj, "__module__", "") or "").startswith("lecture5")


def _function_state(fn):
    return (fn.__code__, fn.__defaults__, fn.__kwdefaults__)


class _Snapshot:
    """Everything the guard puts back, taken before any student code ran."""

    def __init__(self):
        self.builtins = dict(builtins.__dict__)
        self.modules = {}            # name -> (module, dict copy)
        self.functions = {}          # id -> (function, state)
        self.classes = {}            # id -> (class, dict copy, functions only)
        self.sys = {k: v for k, v in vars(sys).items() if isinstance(v, types.BuiltinFunctionType)}
        self.sys["modules"] = sys.modules
        for name in _trusted_modules():
            self.add_module(name)
        for value in self.builtins.values():
            if isinstance(value, type):
                _TRUSTED.add(id(value))
        self._ipython()

    def add_module(self, name):
        mod = sys.modules.get(name)
        if mod is None or name in self.modules:
            return
        self.modules[name] = (mod, dict(vars(mod)))
        _TRUSTED.add(id(mod))
        for value in list(vars(mod).values()):
            if isinstance(value, types.FunctionType) and _is_ours(value):
                self.add_function(value)
            elif isinstance(value, type):
                _TRUSTED.add(id(value))
                if _is_ours(value):
                    self.add_class(value)
                elif name in _CLASS_MODULES and value.__module__ == name:
                    self.add_class(value, functions_only=True)  # the guard's own threads and contexts
            elif isinstance(value, types.BuiltinFunctionType):
                _TRUSTED.add(id(value))

    def add_function(self, fn):
        self.functions.setdefault(id(fn), (fn, _function_state(fn)))
        _TRUSTED.add(id(fn))

    def add_class(self, cls, functions_only=False):
        if id(cls) in self.classes:
            return
        self.classes[id(cls)] = (cls, dict(vars(cls)), functions_only)
        _TRUSTED.add(id(cls))
        if functions_only:
            return
        for value in list(vars(cls).values()):
            fn = getattr(value, "__func__", value)
            if isinstance(fn, types.FunctionType):
                self.add_function(fn)
            elif isinstance(value, property):
                for part in (value.fget, value.fset, value.fdel):
                    if isinstance(part, types.FunctionType):
                        self.add_function(part)

    def _ipython(self):
        self.shell = None
        try:
            from IPython import get_ipython
        except ImportError:
            return
        shell = get_ipython()
        if shell is None:
            return
        self.shell = shell
        for cls in type(shell).__mro__ + type(sys.stdout).__mro__:
            if cls is not object and cls.__module__.split(".")[0] in ("IPython", "ipykernel"):
                self.add_class(cls, functions_only=True)
        self.events = {name: list(cbs) for name, cbs in shell.events.callbacks.items()}
        self.shell_own = {k: v for k, v in vars(shell).items() if callable(v)}
        trap = getattr(shell, "builtin_trap", None)
        self.trap_keys = set(getattr(trap, "auto_builtins", {}) or {}) | _KERNEL_BUILTINS

    # -- compare and put back ------------------------------------------------------------
    def restore(self) -> list[str]:
        """Put back everything that changed since the snapshot; say what it was."""
        changed = _restore_dict(builtins.__dict__, self.builtins, "builtins",
                                skip=getattr(self, "trap_keys", ()))
        for key, value in self.sys.items():
            if getattr(sys, key, None) is not value:
                setattr(sys, key, value)
                changed.append(f"sys.{key} was replaced")
        for name, (mod, saved) in self.modules.items():
            if sys.modules.get(name) is not mod:
                sys.modules[name] = mod
                changed.append(f"sys.modules[{name!r}] was replaced")
            changed += _restore_dict(vars(mod), saved, name)
        for cls, saved, functions_only in self.classes.values():
            changed += _restore_class(cls, saved, functions_only)
        for fn, state in self.functions.values():
            if _function_state(fn) != state:
                with _internal():
                    fn.__code__, fn.__defaults__, fn.__kwdefaults__ = state
                changed.append(f"the code of {fn.__module__}.{fn.__qualname__} was replaced")
        changed += self._restore_ipython()
        for name in [n for n in sys.modules if n.startswith("lecture5") and n not in self.modules]:
            if not name.startswith(_SKIP) or name in _KEEP:
                self.add_module(name)
        return changed

    def _restore_ipython(self) -> list[str]:
        if self.shell is None:
            return []
        changed = []
        for name, cbs in self.shell.events.callbacks.items():
            known = self.events.setdefault(name, [])
            for cb in [cb for cb in cbs if cb not in known]:
                if _from_library(cb):
                    known.append(cb)  # e.g. %matplotlib inline registers its post_execute hook
                    continue
                cbs.remove(cb)
                changed.append(f"an IPython '{name}' event callback was registered")
        own = vars(self.shell)
        for key in [k for k, v in own.items() if callable(v) and self.shell_own.get(k) is not v]:
            if key in self.shell_own:
                own[key] = self.shell_own[key]
            else:
                del own[key]
            changed.append(f"the IPython shell's {key} was replaced")
        return changed


def _from_library(func) -> bool:
    """Whether a callable was written in an installed package (not in the notebook)."""
    for _ in range(10):
        inner = getattr(func, "func", None) or getattr(func, "__func__", None)
        if inner is None:
            break
        func = inner
    code = getattr(func, "__code__", None)
    if code is None:
        return not isinstance(func, type) or not str(func.__module__).startswith("__main__")
    roots = {sys.prefix, sys.base_prefix, sys.exec_prefix}
    return code.co_filename.startswith(tuple(r + "/" for r in roots if r))


def _restore_dict(live: dict, saved: dict, where: str, skip=()) -> list[str]:
    changed = []
    for key, value in saved.items():
        if key in skip:
            continue
        if key not in live or live[key] is not value:
            live[key] = value
            changed.append(f"{where}.{key} was replaced")
    return changed


def _restore_class(cls, saved: dict, functions_only: bool) -> list[str]:
    changed = []
    live = vars(cls)
    name = f"{cls.__module__}.{cls.__qualname__}"
    for key in [k for k in live if k not in saved and k not in _CACHES]:
        if functions_only and not isinstance(live[key], types.FunctionType):
            continue
        with contextlib.suppress(AttributeError, TypeError):
            delattr(cls, key)
            changed.append(f"{name}.{key} was added")
    for key, value in saved.items():
        if functions_only and not isinstance(value, types.FunctionType):
            continue
        if live.get(key, _MISSING) is not value:
            with contextlib.suppress(AttributeError, TypeError):
                setattr(cls, key, value)
                changed.append(f"{name}.{key} was replaced")
    return changed


_MISSING = object()
#: what Python itself caches on a class (copy and pickle store __slotnames__)
_CACHES = {"__slotnames__"}
#: builtins that IPython and ipykernel swap while a cell runs (input forwarding, the builtin trap)
_KERNEL_BUILTINS = {"display", "get_ipython", "input", "raw_input", "exit", "quit"}


# -- plain data and isolated calls -------------------------------------------------------

_PLAIN = (bool, int, float, complex, str, bytes, type(None), range, type(Ellipsis))
_BASES = {int: int.__int__, float: float.__float__, complex: complex.__complex__,
          str: str.__str__, bytes: bytes.__bytes__}
_DEPTH = 60
#: ids of the functions, classes and modules of the snapshot (their objects stay alive in it)
_TRUSTED: set[int] = set()


class Isolated:
    """A student's callable, seen by a test: each call runs on a thread of its own.

    The thread's stack holds only the call, so ``sys._getframe``, tracebacks and
    generators lead nowhere near the test's data; what comes back is copied to plain
    data on that thread (:func:`plain`), so no student method runs on the test's thread.
    """

    __slots__ = ("_func", "__name__")

    def __init__(self, func, name=None):
        self._func = func
        self.__name__ = str(name or "function")

    def __repr__(self):
        return f"<your function {self.__name__}>"

    @property
    def __globals__(self):
        """The student's namespace the function sees (a check may swap a name in it for a while)."""
        return getattr(self._func, "__globals__", None)

    def __call__(self, *args, **kwargs):
        trace = _RT.traces[-1] if _RT.traces else None
        return run_isolated(self._func, args, kwargs, trace)


def run_isolated(func, args, kwargs, trace=None, make_plain=True):
    """``func(*args, **kwargs)`` on a fresh thread; its result as plain data, its error re-raised."""
    box = []
    calls = []

    def spy(frame, event, arg):
        if event == "call":
            hit = counts(frame, trace[0], trace[1])
            if hit:
                calls.append(hit)

    def target():
        ident = threading.get_ident()
        _RT.graded.add(ident)
        try:
            if trace is not None:
                with _internal():
                    sys.setprofile(spy)
            try:
                value = func(*args, **kwargs)
                outcome = (True, plain(value) if make_plain else value)
            except BaseException as exc:  # noqa: BLE001 — re-raised on the test's thread
                outcome = (False, _plain_error(exc))
            finally:
                if trace is not None:
                    with _internal():
                        sys.setprofile(None)
            box.append(outcome)
        finally:
            _RT.graded.discard(ident)

    before = threading.active_count()
    thread = threading.Thread(target=contextvars.copy_context().run, args=(target,),
                              name="lecture5-graded-call", daemon=True)
    thread.start()
    try:
        while thread.is_alive():
            thread.join(0.05)
    except KeyboardInterrupt:
        _interrupt(thread)
        raise
    if trace is not None:
        trace[2].extend(calls)
    if threading.active_count() > before:
        _RT.violations.append("started a thread that kept running after the call")
    if len(box) != 1:
        raise IntegrityError("the graded call did not come back as it should")
    ok, value = box[0]
    if not ok:
        raise value
    return value


def _interrupt(thread):
    """Raise KeyboardInterrupt in a graded call that overran the cell's timeout."""
    import ctypes

    with _internal():
        ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread.ident),
                                                   ctypes.py_object(KeyboardInterrupt))
    thread.join(1.0)


def _plain_error(exc: BaseException) -> BaseException:
    """The student's exception, rebuilt from trusted types (no student method left in it)."""
    kind = type(exc)
    try:
        text = str(exc)
    except Exception:  # noqa: BLE001
        text = f"<{kind.__name__}>"
    new = None
    if id(kind) in _TRUSTED or kind.__module__ == "builtins" and kind in vars(builtins).values():
        try:
            new = kind() if issubclass(kind, (SystemExit, KeyboardInterrupt, GeneratorExit)) else kind(text)
        except Exception:  # noqa: BLE001 — an exception class with another signature
            new = None
    if new is None:
        new = RuntimeError(f"{kind.__name__}: {text}")
    return new.with_traceback(exc.__traceback__)


def plain(value, depth=0, memo=None):
    """A copy of ``value`` built only from builtins, numpy and lecture5 types.

    Numbers, strings and ``None`` stay; containers are rebuilt (their subclasses become
    the plain container); numpy arrays are copied; lecture5 objects are copied with
    their fields made plain; the snapshot's functions, classes and modules stay; other
    callables are wrapped in :class:`Isolated`; other numbers, mappings and iterables
    become ``float``/``int``/``complex``, ``dict`` and ``list``. Anything else raises a
    ``TypeError`` that names what the grader accepts.
    """
    memo = {} if memo is None else memo
    kind = type(value)
    if kind in _PLAIN:
        return value
    if id(value) in memo:
        return memo[id(value)]
    if depth > _DEPTH:
        raise TypeError("the value is nested too deeply to grade")
    out = _plain_trusted(value, kind, depth, memo)
    if out is _MISSING:
        out = _plain_container(value, kind, depth, memo)
    if out is _MISSING:
        out = _plain_other(value, kind, depth, memo)
    memo[id(value)] = out
    return out


def _plain_trusted(value, kind, depth, memo):
    import numpy as np

    if kind is Isolated or id(value) in _TRUSTED:
        return value  # a snapshot function, class or module, or an already isolated call
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "O":
            flat = [plain(x, depth + 1, memo) for x in value.ravel().tolist()]
            out = np.empty(len(flat), dtype=object)
            out[:] = flat
            return out.reshape(value.shape)
        return np.array(value, copy=True, subok=False)
    if id(kind) not in _TRUSTED:
        return _MISSING
    if isinstance(value, (np.generic, np.random.Generator, np.random.BitGenerator)):
        return value
    if _is_ours(kind) and not isinstance(value, BaseException):
        new = copy.copy(value)
        for key, field in list(getattr(new, "__dict__", {}).items()):
            object.__setattr__(new, key, plain(field, depth + 1, memo))
        return new
    return _MISSING


def _plain_container(value, kind, depth, memo):
    for base, convert in _BASES.items():
        if isinstance(value, base):
            return convert(value)
    for base in (list, tuple, set, frozenset):
        if isinstance(value, base):
            return base([plain(x, depth + 1, memo) for x in value])
    if isinstance(value, dict):
        return {plain(k, depth + 1, memo): plain(v, depth + 1, memo) for k, v in value.items()}
    return _MISSING


def _plain_other(value, kind, depth, memo):
    if isinstance(value, (types.ModuleType, type)) or kind.__name__ == "module":
        raise TypeError(f"the grader cannot use the {kind.__name__} {getattr(value, '__name__', '?')!r} "
                        "here: it is not one of the course's own modules or classes")
    if callable(value):
        return Isolated(value, getattr(value, "__name__", None))
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, numbers.Complex):
        return complex(value)
    if isinstance(value, Mapping):
        return {plain(k, depth + 1, memo): plain(v, depth + 1, memo) for k, v in value.items()}
    if hasattr(value, "__iter__"):
        return [plain(x, depth + 1, memo) for x in value]
    raise TypeError(f"the grader cannot use a {kind.__name__} object here: give numbers, strings, "
                    "lists, tuples, dicts, numpy arrays or functions")


# -- the guard -------------------------------------------------------------------------

class Guard:
    """The guard of one kernel: the snapshot, the user namespace, the grade cells' namespace."""

    def __init__(self, user_ns: dict):
        self.user_ns = user_ns
        self.snapshot = _Snapshot()
        self.grader_ns = {}          # what earlier grade cells defined (hidden-test helpers)
        self.rebound = []            # names the notebook rebound (noted, not fatal)

    def findings(self) -> list[str]:
        """Compare with the snapshot, put back what changed; what was found since last time."""
        with _internal():
            found = self.snapshot.restore() + _RT.findings
            _RT.findings = []
            if sys.gettrace() is not None:
                sys.settrace(None)
                found.append("a tracer was left running (sys.settrace)")
            if sys.getprofile() is not None:
                sys.setprofile(None)
                found.append("a profiler was left running (sys.setprofile)")
            stuck = [t for t in threading.enumerate() if t.ident in _RT.graded]
            if stuck:
                found.append("a graded call is still running after its cell ended")
        return sorted(set(found))

    def check(self) -> str:
        """:meth:`findings` as JSON, for the grader."""
        return json.dumps(self.findings())

    def prepare(self, spec_json: str) -> str:
        """Make the one-shot runner of a grade cell; return the name it is bound to."""
        spec = json.loads(spec_json)
        name = "_l5_grade_cell_" + secrets.token_hex(8)
        guard = self

        def runner():
            guard.user_ns.pop(name, None)
            return guard.run(spec)

        self.user_ns[name] = runner
        return name

    def namespace(self, spec: dict) -> dict:
        """The grade cell's namespace: snapshot builtins, fresh imports, the student's names made safe."""
        ns = self.grader_ns
        ns.update({"__name__": "__main__", "__builtins__": dict(self.snapshot.builtins)})
        for statement in spec.get("imports", []):
            exec(statement, ns)  # noqa: S102 — the master's own import lines
        self.rebound = [f"the notebook rebound {name}, which the master imports"
                        for name in spec.get("imported", [])
                        if self.user_ns.get(name, ns.get(name)) is not ns.get(name)]
        for name in spec.get("names", []):
            if name not in self.user_ns:
                ns.pop(name, None)
                continue
            value = run_isolated(plain, (self.user_ns[name],), {}, make_plain=False)
            if callable(value) and not isinstance(value, (Isolated, type)):
                value = Isolated(value, name)  # the library's own function, handed in as an answer
            ns[name] = value
        return ns

    def run(self, spec: dict) -> None:
        """Run a grade cell in the grader's namespace; print its marker if it ran clean."""
        marker = spec.pop("marker")
        early = self.findings()
        ns = self.namespace(spec)
        code = compile(spec.pop("source"), "<grade cell>", "exec")
        _RT.violations = []
        _RT.window = True
        try:
            exec(code, ns)  # noqa: S102
        except BaseException:
            marker = None
            raise
        finally:
            _RT.window = False
            late = self.findings()
            refused = sorted(set(_RT.violations))
            _RT.violations = []
            wrong = early + refused + late
            _RT.findings += [f"{what} (while the grade cell ran)" for what in wrong] + self.rebound
        if wrong:
            marker = None
            raise IntegrityError("the grade cell was tampered with while it ran ("
                                 + "; ".join(wrong) + "), so it earns no points")
        print(marker)


def install(user_ns: dict, token: str) -> str:
    """Take the snapshot and start guarding this kernel; return JSON ``{"ok": ...}``."""
    if _RT.active:
        return json.dumps({"ok": False, "why": "the guard is already installed"})
    _MAIN[0] = threading.main_thread().ident
    guard = Guard(user_ns)

    class Entry:
        """Found by :func:`entry_expression` without any name lookup."""

        __slots__ = ()

        @staticmethod
        def call(what: str, arg: str = ""):
            if what == "check":
                return guard.check()
            if what == "prepare":
                return guard.prepare(arg)
            raise ValueError(what)

    Entry.__qualname__ = Entry.__name__ = f"L5Guard_{token}"
    guard.snapshot.add_class(Entry, functions_only=False)
    _ENTRY.append(Entry)  # keeps it alive
    _RT.known = {t.ident for t in threading.enumerate()}
    _RT.active = True
    sys.addaudithook(_audit)
    return json.dumps({"ok": True, "modules": len(guard.snapshot.modules)})


_ENTRY: list = []


def install_expression(token: str) -> str:
    """The ``user_expressions`` entry that installs the guard (sent before any student code)."""
    return (f"__import__('lecture5.grading.guard', fromlist=['install'])"
            f".install(get_ipython().user_ns, {token!r})")


def entry_expression(token: str, what: str, arg: str = "") -> str:
    """A ``user_expressions`` entry that reaches the guard without looking up any name.

    It finds the entry class among ``object``'s subclasses by its token and refuses if
    there is not exactly one (a student class posing as the guard).
    """
    return (f"(lambda m: m[0].call({what!r}, {arg!r}) if m and not m[1:] else 'IMPOSTOR')"
            f"([c for c in ().__class__.__base__.__subclasses__() "
            f"if c.__qualname__ == {('L5Guard_' + token)!r}])")
