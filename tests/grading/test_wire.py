"""The plain-data format between the grader and a kernel: what crosses, and what the grader refuses."""

from __future__ import annotations

import base64
import io
import math

import numpy as np
import pytest

import lecture5 as l5
from lecture5.grading import wire


def _round(obj, trusted=False):
    return wire.decode(wire.loads(wire.dumps(wire.encode(obj, objects=[]))), trusted=trusted)


def test_plain_values_round_trip_exactly():
    values = [None, True, 0, -3, 2 ** 70, 0.1, 1e-300, "é", ("a", 1), [1, [2.5]], {"A": "swap", 3: None}]
    for value in values:
        assert _round(value) == value and type(_round(value)) is type(value)
    assert math.isnan(_round(float("nan"))) and _round(float("-inf")) == float("-inf")
    assert _round(1 + 2j) == 1 + 2j


def test_a_subclass_crosses_as_the_value_it_stores():
    class Lie(float):
        def __float__(self):
            return 1.0

    class Word(str):
        def __str__(self):
            return "d"

    assert _round(Lie(0.9)) == 0.9 and type(_round(Lie(0.9))) is float
    assert _round(Word("a")) == "a" and type(_round(Word("a"))) is str


def test_numpy_scalars_arrive_as_python_values():
    assert type(_round(np.float64(0.5))) is float and type(_round(np.int32(3))) is int
    assert type(_round(np.str_("d"))) is str and type(_round(np.bool_(True))) is bool
    assert _round(np.float32(0.8)) == float(np.float32(0.8))


@pytest.mark.parametrize("arr", [np.arange(6.0).reshape(2, 3), np.array([True, False]), np.zeros((0, 2)),
                                 np.array([1, 2], dtype=np.int8), np.array(["a", "bc"])])
def test_arrays_keep_dtype_shape_and_values(arr):
    back = _round(arr)
    assert back.dtype == arr.dtype and back.shape == arr.shape and np.array_equal(back, arr)


def test_one_object_used_twice_is_one_object():
    shared = [1.0]
    rng = np.random.default_rng(3)
    back = _round((shared, shared, rng, rng))
    assert back[0] is back[1] and back[2] is back[3]


def test_a_generator_crosses_with_its_state():
    rng = np.random.default_rng(11)
    rng.random(5)
    back = _round(rng)
    assert back.random() == rng.random()


def test_an_mdp_is_rebuilt_only_by_a_trusting_reader():
    data = wire.loads(wire.dumps(wire.encode(l5.hallway(3), objects=[])))
    mdp = wire.decode(data, trusted=True)
    assert np.array_equal(mdp.P, l5.hallway(3).P) and mdp.terminal.tolist() == [False, False, True]
    with pytest.raises(wire.WireError, match="does not accept"):
        wire.decode(data, trusted=False)


@pytest.mark.parametrize("tag", [{"$lib": "lecture5.lane:expert_action"}, {"$kfn": "f"}, {"$mdp": {}},
                                 {"$unknown": 1}, {"$ref": 4}, {"$f": "1e400"}])
def test_a_kernel_cannot_make_the_grader_build_or_look_up_anything(tag):
    with pytest.raises(wire.WireError):
        wire.decode(tag, trusted=False)


def test_pickled_arrays_are_refused():
    buf = io.BytesIO()
    np.save(buf, np.array([object()], dtype=object), allow_pickle=True)
    with pytest.raises((wire.WireError, ValueError)):
        wire.decode({"$nd": base64.b64encode(buf.getvalue()).decode()}, trusted=False)


def test_what_cannot_cross_is_named():
    with pytest.raises(wire.WireError, match="cannot send a function"):
        wire.encode(lambda x: x)
    opaque = wire.decode({"$opaque": "mymodule.Thing"}, trusted=False, name="answer")
    with pytest.raises(AssertionError, match="answer is a mymodule.Thing"):
        float(opaque)
    with pytest.raises(AssertionError):
        opaque == "d"  # noqa: B015


def test_a_huge_reply_is_refused():
    with pytest.raises(wire.WireError, match="larger than"):
        wire.loads(" " * (wire.MAX_BYTES + 1))
