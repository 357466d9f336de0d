"""The personal numbers (lecture5.personal): where the login comes from, and what it draws."""

from __future__ import annotations

import itertools
import math

import pytest

from lecture5 import personal
from lecture5.checks import ch02, ch03, ch04, ch05, ch06, ch08, ch09
from lecture5.student.names import safe_name

#: Every graded personal item: (its item, the reference its check computes).
GRADED = {
    "Exercise 2.4": ("trajectory", ch02._trajectory_prob),
    "Exercise 3.3": ("corridor", ch03._corridor),
    "Exercise 4.2": ("chain", ch04._chain),
    "Exercise 5.4a": ("sweeps", ch05._sweep2_B),
    "Exercise 5.4b": ("sweeps", ch05._sweep2_A),
    "Exercise 6.4": ("least_squares", ch06._ls_weight),
    "Exercise 8.4a": ("slips", ch08._my_bound),
    "Exercise 8.4b": ("slips", ch08._my_last_step),
    "Exercise 9.3a": ("round", ch09._my_pairs),
    "Exercise 9.3b": ("round", ch09._my_gain),
}
LOGINS = [f"{first}{k}" for first in ("s", "jdoe", "anna.b", "x") for k in range(250)]


def answers(login, labels=None):
    return {label: f(personal.numbers(item, login)) for label, (item, f) in GRADED.items()
            if labels is None or label in labels}


def test_the_login_is_read_in_order(tmp_path):
    personal.remember("filed", tmp_path)
    env = {"LECTURE5_STUDENT": "graded", "JUPYTERHUB_USER": "hub"}
    assert personal.source(env, tmp_path) == ("graded", "LECTURE5_STUDENT")
    assert personal.source({"JUPYTERHUB_USER": "hub"}, tmp_path) == ("hub", "JUPYTERHUB_USER")
    assert personal.source({}, tmp_path) == ("filed", personal.LOGIN_FILE)
    assert personal.source({"JUPYTERHUB_USER": "x", "BINDER_LAUNCH_HOST": "h"}, tmp_path) == ("filed", personal.LOGIN_FILE)
    assert personal.source({"LECTURE5_STUDENT": "  "}, tmp_path / "none") == ("", "")


def test_remember_refuses_an_empty_login_and_the_file_ignores_comments(tmp_path):
    with pytest.raises(ValueError, match="letter or digit"):
        personal.remember("  ", tmp_path)
    (tmp_path / personal.LOGIN_FILE).write_text("# a comment\n\n  Zoë \n")
    assert personal.read_login_file(tmp_path) == "Zoë"


def test_without_a_login_an_item_says_how_to_set_one(monkeypatch, tmp_path, capsys):
    monkeypatch.delenv("LECTURE5_STUDENT", raising=False)
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    monkeypatch.chdir(tmp_path)
    assert personal.show("corridor") is None
    out = capsys.readouterr().out
    assert "No login is set" in out and 'l5.login("your LMS login")' in out and "Traceback" not in out
    with pytest.raises(personal.NoLogin):
        personal.numbers("corridor")


def test_the_key_is_the_handin_naming_rule_in_lower_case():
    for raw in ("Zoë O'Brien", "Doe, Jane", "bob.smith@uni", "  ", "A_B", "José-María", "x..y.", "—"):
        assert personal.key(raw) == safe_name(raw).lower()


def test_the_numbers_are_a_function_of_login_and_item_only():
    for item in personal.ITEMS:
        assert personal.numbers(item, "Alice ") == personal.numbers(item, "alice")
        assert personal.numbers(item, "alice").line().startswith(f"Your numbers (alice) for {item}: ")
        assert personal.LINE.search(personal.numbers(item, "alice").line())["item"] == item


def test_two_logins_differ_in_at_least_eight_graded_items():
    assert len(GRADED) >= 8 and len({personal.ITEMS[i].chapter for i, _ in GRADED.values()}) >= 5
    a, b = answers("alice"), answers("bob")
    assert sum(not math.isclose(a[k], b[k], abs_tol=1e-3) for k in GRADED) >= 8


def test_distinct_logins_give_distinct_numbers_with_high_probability():
    draws = {login: {item: personal.numbers(item, login).values for item in personal.ITEMS} for login in LOGINS}
    whole = {repr(sorted(d.items())) for d in draws.values()}
    assert len(whole) == len(LOGINS), "two logins share every personal number"
    for item in personal.ITEMS:   # per item, a pair of students shares its numbers rarely
        pairs = list(itertools.combinations(LOGINS[:300], 2))
        same = sum(draws[a][item] == draws[b][item] for a, b in pairs)
        assert same / len(pairs) < 0.02, f"{item}: {same} of {len(pairs)} pairs share their numbers"
    for a, b in itertools.combinations(LOGINS[:400], 2):   # two honest students never look like a copy
        shared = sum(draws[a][item] == draws[b][item] for item in personal.ITEMS)
        assert shared < 3, f"{a} and {b} share {shared} items (grading.logins flags three)"


@pytest.mark.parametrize("item", list(personal.ITEMS))
def test_every_draw_is_sensible_and_hand_computable(item):
    for login in LOGINS[:400]:
        n = personal.numbers(item, login)
        for name, v in n.values.items():
            if isinstance(v, float):
                assert v == round(v, 3), f"{item}.{name} = {v} is not a nice decimal"
        if item == "trajectory":
            assert min(n.p_right, n.p_stay, n.p_left) >= 0.05 and math.isclose(n.p_right + n.p_stay + n.p_left, 1)
        if item in ("corridor", "sweeps"):
            assert n.step_cost < 0 < n.dock_reward and 0 < n.gamma < 1
        if item == "chain":
            assert n.r_A != 0 and n.r_B != 0 and 0 < n.gamma < 1
        if item == "least_squares":
            assert len(set(n.s)) >= 2 and all(s != 0 for s in n.s)
        if item == "slips":
            assert 0 < n.epsilon < 0.05 and n.epsilon != 0.02 and 10 <= n.horizon <= 60
        if item == "round":   # the car leaves the road before the end, so both of the round's rules matter
            assert len(n.kicks) == n.horizon and sum(k != 0 for k in n.kicks) == n.kicked
            assert 0 < ch09._my_pairs(n) < n.horizon - 1
            assert len(ch09._my_visited(n, on_road_only=False)) == n.horizon


def test_each_graded_answer_is_far_from_the_lectures_numbers_for_most_logins():
    lecture = {"Exercise 3.3": 0.458, "Exercise 4.2": 0.8, "Exercise 5.4a": 1.0, "Exercise 5.4b": 0.8}
    for label, value in lecture.items():
        hits = sum(abs(answers(login, [label])[label] - value) <= 5e-4 for login in LOGINS[:300])
        assert hits <= 3, f"{label}: {hits} logins have the lecture's own answer"
