"""Plain data between the grader and a student's kernel: JSON, with numpy arrays as ``.npy`` bytes.

The grader never unpickles, evaluates or imports anything a kernel sends. What crosses
the line is JSON text whose objects are one of a few tagged shapes:

=================  ==========================================  =========================
tag                what                                        direction
=================  ==========================================  =========================
``$f``             a float that JSON cannot spell (nan, inf)   both
``$t`` / ``$l``    a tuple / a list                            both
``$d``             a dict, as a list of ``[key, value]`` pairs both
``$nd``            a numeric numpy array, base64 ``.npy``      both (loaded without pickle)
``$rng``           a numpy ``Generator``: its bit generator    both (state only)
                   and state, plain integers
``$fn``            "this value is a function": called by name  kernel → grader
``$opaque``        anything else: only its type's name         kernel → grader
``$mdp``           a :class:`~lecture5.mdp.TabularMDP`         grader → kernel
``$lib``           a function of the course library, by name   grader → kernel
``$kfn``           a function of the student's, by name        grader → kernel
``$def``/``$ref``  the first / a later use of one object       both
=================  ==========================================  =========================

``$def``/``$ref`` keep identity within one message: the same generator (or array) passed
to many calls of a batch is one object in the kernel too, so its state carries from one
call to the next exactly as it would in one process.

:func:`encode` and :func:`decode` are the two halves; ``trusted=False`` (the grader reading
a kernel's reply) refuses every tag that would make the reader build or look up anything
but plain data.

Examples
--------
>>> import numpy as np
>>> data = encode({"V": np.array([0.5, 1.0]), "gamma": 0.9, "name": ("a", None)})
>>> back = decode(data, trusted=False)
>>> back["V"].tolist(), back["gamma"], back["name"]
([0.5, 1.0], 0.9, ('a', None))
>>> decode(encode(float("nan")), trusted=False) != decode(encode(float("nan")), trusted=False)
True
"""

from __future__ import annotations

import base64
import io
import json
import math
import numbers

import numpy as np

__all__ = ["encode", "decode", "dumps", "loads", "Opaque", "WireError", "MAX_BYTES"]

#: The largest reply the grader reads (bytes of JSON text).
MAX_BYTES = 64 * 1024 * 1024

_NUMERIC_KINDS = "biufc"


class WireError(ValueError):
    """Data that is not one of the shapes of :mod:`lecture5.grading.wire`."""


class Opaque:
    """A value the kernel could not send as plain data: only its type's name crossed.

    Any use of it in a test fails with a message that names the type.
    """

    def __init__(self, type_name: str, name: str = "the value"):
        self.type_name = str(type_name)[:200]
        self.name = name

    def _fail(self, *args, **kwargs):
        raise AssertionError(f"{self.name} is a {self.type_name}, which the grader cannot read as plain "
                             "data (numbers, strings, lists, dicts, numpy arrays)")

    __call__ = __iter__ = __len__ = __getitem__ = __float__ = __int__ = __index__ = _fail
    __add__ = __radd__ = __sub__ = __rsub__ = __mul__ = __rmul__ = __truediv__ = _fail
    __lt__ = __le__ = __gt__ = __ge__ = __bool__ = __array__ = _fail

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        self._fail()

    def __eq__(self, other):
        self._fail()

    __hash__ = object.__hash__

    def __repr__(self):
        return f"<{self.type_name} from the kernel>"


# --------------------------------------------------------------------------- encode

def _npy(arr: np.ndarray) -> str:
    buf = io.BytesIO()
    np.save(buf, np.ascontiguousarray(arr), allow_pickle=False)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _float(x: float):
    return x if math.isfinite(x) else {"$f": repr(x)}


def encode(obj, *, memo: dict | None = None, objects: list | None = None, functions=None,
           library=None, kernel_functions=None, depth: int = 0):
    """``obj`` as JSON-able data (see the module docstring for the tags).

    ``functions(obj)`` is asked for a callable that is not a course or student function
    (the kernel side answers ``{"$fn": ...}``); ``library(obj)`` returns the dotted name of
    a course-library function or None; ``kernel_functions(obj)`` the name of a student
    function proxy or None. ``memo``/``objects`` keep identity: pass the same ones to every
    :func:`encode` of one message.
    """
    memo = {} if memo is None else memo
    if depth > 60:
        raise WireError("nested too deeply")
    kw = dict(memo=memo, objects=objects, functions=functions, library=library,
              kernel_functions=kernel_functions, depth=depth + 1)
    if obj is None or isinstance(obj, (bool, str)) and type(obj) in (bool, str):
        return obj
    if isinstance(obj, np.generic) and obj.dtype.kind in _NUMERIC_KINDS + "U":
        return encode(obj.item(), **kw)
    # A subclass of a plain type crosses as the value it stores, whatever its methods say of it.
    if isinstance(obj, bool):
        return bool(obj)
    if isinstance(obj, int):
        return int.__int__(obj)
    if isinstance(obj, float):
        return _float(float.__float__(obj))
    if isinstance(obj, str):
        return str.__str__(obj)
    if isinstance(obj, complex):
        return {"$c": [_float(complex.__complex__(obj).real), _float(complex.__complex__(obj).imag)]}
    if isinstance(obj, numbers.Integral) and not isinstance(obj, np.ndarray):
        return int(obj)
    if isinstance(obj, numbers.Real) and not isinstance(obj, np.ndarray):
        return _float(float(obj))
    key = id(obj)
    if key in memo:
        return {"$ref": memo[key]}
    tagged = _tagged(obj, kw)
    if tagged is None:
        return None
    if isinstance(obj, (list, dict, np.ndarray, np.random.Generator)) or "$mdp" in tagged:
        memo[key] = len(memo)
        if objects is not None:
            objects.append(obj)  # keep it alive: ids are only unique among live objects
        return {"$def": memo[key], "v": tagged}
    return tagged


def _tagged(obj, kw):
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind not in _NUMERIC_KINDS:
            if obj.dtype.kind == "U":
                return {"$nd": _npy(obj)}
            return _opaque_or_raise(obj, kw)
        return {"$nd": _npy(obj)}
    if isinstance(obj, tuple):
        return {"$t": [encode(x, **kw) for x in obj]}
    if isinstance(obj, list):
        return {"$l": [encode(x, **kw) for x in obj]}
    if isinstance(obj, dict):
        return {"$d": [[encode(k, **kw), encode(v, **kw)] for k, v in obj.items()]}
    if isinstance(obj, np.random.Generator):
        bg = obj.bit_generator
        return {"$rng": {"bit_generator": type(bg).__name__, "state": _plain_state(bg.state)}}
    if type(obj).__name__ == "TabularMDP" and type(obj).__module__ == "lecture5.mdp":
        return {"$mdp": {"P": encode(obj.P, **kw), "R": encode(obj.R, **kw),
                         "terminal": encode(obj.terminal, **kw),
                         "state_names": list(obj.state_names), "action_names": list(obj.action_names)}}
    if kw["kernel_functions"] is not None:
        name = kw["kernel_functions"](obj)
        if name is not None:
            return {"$kfn": name}
    if kw["library"] is not None and callable(obj):
        name = kw["library"](obj)
        if name is not None:
            return {"$lib": name}
    if callable(obj) and kw["functions"] is not None:
        return kw["functions"](obj)
    return _opaque_or_raise(obj, kw)


def _opaque_or_raise(obj, kw):
    if kw["functions"] is not None:  # the kernel side: describe what cannot cross
        return {"$opaque": f"{type(obj).__module__}.{type(obj).__qualname__}"}
    raise WireError(f"cannot send a {type(obj).__name__} to the kernel")


def _plain_state(state):
    """A bit generator's state as plain JSON (ints, strings, dicts)."""
    if isinstance(state, dict):
        return {str(k): _plain_state(v) for k, v in state.items()}
    if isinstance(state, np.ndarray):
        return {"$nd": _npy(state)}
    if isinstance(state, (np.integer, int)):
        return int(state)
    if isinstance(state, (str, float)):
        return state
    raise WireError(f"unexpected generator state of type {type(state).__name__}")


# --------------------------------------------------------------------------- decode

def _load_npy(text: str) -> np.ndarray:
    if not isinstance(text, str):
        raise WireError("an array must be base64 text")
    raw = base64.b64decode(text.encode("ascii"), validate=True)
    arr = np.load(io.BytesIO(raw), allow_pickle=False)
    if arr.dtype.kind not in _NUMERIC_KINDS + "U":
        raise WireError(f"arrays of dtype {arr.dtype} are not plain data")
    return arr


def _state_back(state):
    if isinstance(state, dict):
        if set(state) == {"$nd"}:
            return _load_npy(state["$nd"])
        return {str(k): _state_back(v) for k, v in state.items()}
    if isinstance(state, (int, str, float)) and not isinstance(state, bool):
        return state
    raise WireError("a generator state holds only integers, strings and dicts")


def make_generator(spec: dict) -> np.random.Generator:
    """A numpy Generator from ``{"bit_generator": name, "state": ...}`` (only numpy's own bit generators)."""
    name = spec.get("bit_generator") if isinstance(spec, dict) else None
    if name not in ("PCG64", "PCG64DXSM", "MT19937", "Philox", "SFC64"):
        raise WireError(f"unknown bit generator {name!r}")
    bg = getattr(np.random, name)()
    bg.state = _state_back(spec.get("state"))
    return np.random.Generator(bg)


def decode(data, *, trusted: bool, table: dict | None = None, resolve=None, name: str = "the value",
           depth: int = 0):
    """The object that :func:`encode` wrote as ``data``.

    ``trusted=False`` (a kernel's reply, read by the grader) accepts only plain data and
    ``$fn``/``$opaque``/``$rng`` markers; ``$fn`` becomes ``resolve("$fn", value)`` when
    given, else an :class:`Opaque`. ``trusted=True`` (a grader's request, read by the
    kernel) also builds MDPs and looks up ``$lib``/``$kfn`` with ``resolve(tag, name)``.
    """
    table = {} if table is None else table
    if depth > 60:
        raise WireError("nested too deeply")
    kw = dict(trusted=trusted, table=table, resolve=resolve, name=name, depth=depth + 1)
    if data is None or isinstance(data, (bool, int, float, str)):
        return data
    if isinstance(data, list):  # plain JSON lists are lists
        return [decode(x, **kw) for x in data]
    if not isinstance(data, dict) or len(data) not in (1, 2):
        raise WireError(f"not a wire object: {type(data).__name__}")
    if "$ref" in data:
        if data["$ref"] not in table:
            raise WireError("a reference to an object not defined before it")
        return table[data["$ref"]]
    if "$def" in data:
        return _define(data, kw)
    (tag, value), = data.items()
    return _tagged_value(tag, value, kw)


def _define(data: dict, kw: dict):
    """A ``$def``: the object, entered in the table before its items (a list may hold itself)."""
    table = kw["table"]
    index = data["$def"]
    if not isinstance(index, int) or isinstance(index, bool) or index in table:
        raise WireError("a bad object definition")
    inner = data.get("v")
    if isinstance(inner, dict) and "$l" in inner:
        table[index] = out = []
        out.extend(decode(x, **kw) for x in _list(inner["$l"]))
        return out
    if isinstance(inner, dict) and "$d" in inner:
        table[index] = out = {}
        for pair in _list(inner["$d"]):
            k, v = _pair(pair)
            out[_key(decode(k, **kw))] = decode(v, **kw)
        return out
    table[index] = decode(inner, **kw)
    return table[index]


def _tagged_value(tag: str, value, kw: dict):
    """One tagged shape; the tags that build or look up anything only for a trusting reader."""
    if tag == "$f":
        if value not in ("nan", "inf", "-inf"):
            raise WireError("a float tag holds nan, inf or -inf")
        return float(value)
    if tag == "$c":
        real, imag = _list(value)
        return complex(decode(real, **kw), decode(imag, **kw))
    if tag in ("$t", "$l"):
        items = [decode(x, **kw) for x in _list(value)]
        return tuple(items) if tag == "$t" else items
    if tag == "$d":
        return {_key(decode(k, **kw)): decode(v, **kw) for k, v in (_pair(p) for p in _list(value))}
    if tag == "$nd":
        return _load_npy(value)
    if tag == "$rng":
        return make_generator(value)
    if tag == "$opaque":
        return Opaque(str(value), kw["name"])
    if tag == "$fn":
        resolve = kw["resolve"]
        return resolve("$fn", str(value)) if resolve is not None else Opaque("function", kw["name"])
    if not kw["trusted"]:
        raise WireError(f"the grader does not accept {tag!r} from a kernel")
    if tag == "$mdp":
        from ..mdp import TabularMDP

        v = value if isinstance(value, dict) else {}
        return TabularMDP(decode(v.get("P"), **kw), decode(v.get("R"), **kw),
                          terminal=decode(v.get("terminal"), **kw),
                          state_names=v.get("state_names"), action_names=v.get("action_names"))
    if tag in ("$lib", "$kfn"):
        return kw["resolve"](tag, str(value))
    raise WireError(f"unknown tag {tag!r}")


def _list(value) -> list:
    if not isinstance(value, list):
        raise WireError("expected a list")
    return value


def _pair(p):
    if not (isinstance(p, list) and len(p) == 2):
        raise WireError("a dict entry must be a [key, value] pair")
    return p


def _key(k):
    if isinstance(k, (list, dict, np.ndarray)):
        raise WireError("a dict key must be a number, a string or a tuple")
    return k


def dumps(data) -> str:
    """JSON text of encoded data (floats spelled exactly, by repr)."""
    return json.dumps(data, separators=(",", ":"), allow_nan=False)


def loads(text: str):
    """Encoded data from JSON text, refusing text longer than :data:`MAX_BYTES`."""
    if not isinstance(text, str):
        raise WireError("expected JSON text")
    if len(text) > MAX_BYTES:
        raise WireError(f"a reply of {len(text):,} bytes is larger than the grader reads")
    return json.loads(text)
