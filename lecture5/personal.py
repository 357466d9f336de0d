"""Personal numbers: every student's own parameters for the "Now yours" items, drawn from their login.

The login (:func:`student`) is read, in order, from

1. ``LECTURE5_STUDENT`` (the grader sets it to the submitting student's id, for every kernel
   and for its own expected values);
2. ``JUPYTERHUB_USER`` (on a JupyterHub nothing needs typing; ignored on Binder, where it
   names nobody);
3. the file :data:`LOGIN_FILE` in the notebook folder, written once by chapter 0's login form
   (``l5.login()``) or by ``l5.login("jdoe")``, read by every chapter in that folder and
   carried in the hand-in zip.

The parameters of an item are a pure function of ``(login, item)`` (:func:`numbers`): a
SHA-256 of the normalised login and the item's name picks each value from a grid of nice,
hand-computable decimals (:data:`ITEMS`), so the grader, recomputing them from the
submitter's id in its own process, gets the same numbers as the student's kernel did, and two
logins differ in most items. Nothing here is secret: the numbers are printed for the student
(:func:`show`, ``Your numbers (alice): …``), and each answer is the student's own to compute.

Only the standard library: the self-checks, the hidden tests (in the grader) and the hand-in
all read the login through this one module.

Examples
--------
>>> n = numbers("corridor", "alice")
>>> n == numbers("corridor", " Alice ")          # case and spaces do not matter
True
>>> n.login, sorted(n.values)
('alice', ['dock_reward', 'gamma', 'step_cost', 'steps'])
>>> numbers("corridor", "alice") != numbers("corridor", "bob")
True
"""

from __future__ import annotations

import hashlib
import os
import re
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["STUDENT_VAR", "HUB_VAR", "LOGIN_FILE", "ITEMS", "HOW_TO_LOGIN", "NoLogin", "Numbers", "key",
           "student", "source", "remember", "read_login_file", "numbers", "show", "mine", "LINE"]

#: The variable the grader sets to the submitting student's id (and a TA or a test may set by hand).
STUDENT_VAR = "LECTURE5_STUDENT"
#: JupyterHub's user name.
HUB_VAR = "JUPYTERHUB_USER"
#: The file in the notebook folder that remembers the login the student typed once.
LOGIN_FILE = "lecture5-login.txt"
#: Binder's variables (a hub user there is a random name, not a student).
_BINDER = ("BINDER_LAUNCH_HOST", "BINDER_REQUEST", "BINDER_REPO_URL", "BINDER_SERVICE_HOST")

HOW_TO_LOGIN = ("No login is set, so there are no personal numbers yet. Run the login cell at the top of "
                "chapter 0 (00_hallway.ipynb) and type your LMS login, or run l5.login(\"your LMS login\") "
                "in any cell; then rerun this cell. Use the login your course hands in under: the grader "
                "computes your numbers from it.")

#: How a personal item's parameters are printed; the grader reads it back from saved outputs.
LINE = re.compile(r"Your numbers \((?P<login>[^)]*)\) for (?P<item>[\w-]+): (?P<values>.*)")


class NoLogin(LookupError):
    """No login is set: :data:`HOW_TO_LOGIN` says how to set one."""


def _steps(lo: float, hi: float, step: float) -> tuple[float, ...]:
    n = int(round((hi - lo) / step))
    return tuple(round(lo + k * step, 6) for k in range(n + 1))


@dataclass(frozen=True)
class Item:
    """One personal item: the grid of each parameter, what it is called in the printout, and a
    ``valid(values)`` rule that keeps degenerate draws out (redrawn, deterministically)."""

    name: str
    chapter: str
    grids: dict
    words: dict
    valid: object = None



def _items():
    return {
        # chapter 2: the probability of one trajectory under a personal stochastic policy of the hallway
        "trajectory": Item("trajectory", "02_policy_trajectory",
                           {"p_right": _steps(0.5, 0.8, 0.05), "p_stay": _steps(0.1, 0.3, 0.05),
                            "pattern": tuple(range(8))},
                           {"p_right": "", "p_stay": "", "pattern": ""},
                           valid=lambda v: round(1 - v["p_right"] - v["p_stay"], 6) >= 0.05),
        # chapter 3: a corridor trip: `steps` moves at `step_cost`, then the dock's reward
        "corridor": Item("corridor", "03_return",
                         {"step_cost": _steps(-0.5, -0.05, 0.05), "dock_reward": _steps(1.0, 5.0, 0.5),
                          "gamma": _steps(0.5, 0.95, 0.05), "steps": (2, 3, 4, 5)},
                         {"step_cost": "step cost {v:g}", "dock_reward": "dock reward +{v:g}",
                          "gamma": "γ = {v:g}", "steps": "{v} steps before the dock"}),
        # chapter 4: a chain A → B → C → end under one policy
        "chain": Item("chain", "04_values",
                      {"r_A": _steps(-1.0, 1.0, 0.25), "r_B": _steps(-1.0, 1.0, 0.25), "r_C": _steps(0.5, 4.0, 0.5),
                       "gamma": _steps(0.5, 0.95, 0.05)},
                      {"r_A": "r(A) = {v:g}", "r_B": "r(B) = {v:g}", "r_C": "r(C) = {v:g}", "gamma": "γ = {v:g}"},
                      valid=lambda v: v["r_A"] != 0 and v["r_B"] != 0),
        # chapter 5: two sweeps by hand on the chain A → B → DOCK under "right with probability p, else stay"
        "sweeps": Item("sweeps", "05_bellman",
                       {"p_right": _steps(0.5, 0.9, 0.1), "step_cost": _steps(-0.5, -0.1, 0.1),
                        "dock_reward": _steps(1.0, 4.0, 0.5), "gamma": _steps(0.5, 0.95, 0.05)},
                       {"p_right": "P(right) = {v:g}", "step_cost": "step cost {v:g}",
                        "dock_reward": "dock reward +{v:g}", "gamma": "γ = {v:g}"}),
        # chapter 6: a one-weight clone a = w·s fitted by least squares to three demonstrations
        "least_squares": Item("least_squares", "06_behavior_cloning",
                              {"s": tuple((a, b, c) for a in (-2, -1, 1) for b in (1, 2) for c in (2, 3, 4)),
                               "w_true": _steps(-1.5, -0.3, 0.1), "noise": tuple(range(6))},
                              {"s": "states {v}", "w_true": "", "noise": ""}),
        # chapter 8: a clone's per-step slip probability and horizon
        "slips": Item("slips", "08_cliff_cost",
                      # ε = 0.02 is the lecture's own (its numbers are printed before the item)
                      {"epsilon": tuple(e for e in _steps(0.004, 0.03, 0.002) if e != 0.02),
                       "horizon": tuple(range(10, 61, 2))},
                      {"epsilon": "ε = {v:g}", "horizon": "H = {v:g} steps"}),
        # chapter 9: one DAgger round of the clean clone over one episode of `horizon` steps, kicked by
        # `kick` rad/s on `kicked` steps from step `start` on; every draw leaves the road before the
        # episode ends (tests/library/test_personal.py), so both of the round's rules matter
        "round": Item("round", "09_dagger_preview",
                      {"horizon": tuple(range(16, 31)), "kick": (-2.0, -1.75, -1.5, -1.25, 1.25, 1.5, 1.75, 2.0),
                       "kicked": (3, 4, 5), "start": tuple(range(5))},
                      {"horizon": "", "kick": "", "kicked": "", "start": ""}),
    }


#: The personal items, by name.
ITEMS: dict[str, Item] = _items()

#: The action sequences of chapter 2's trajectory item (R right, S stay, L left), started on tile 3 of
#: a ten-tile hallway: no sequence reaches a wall or the dock, and none is so unlikely that 4 decimals
#: lose it.
PATTERNS = ("RRSR", "RSRR", "RRLR", "RLRR", "RRSL", "RSRL", "SRRR", "RRRL")
#: The action-noise of chapter 6's item: the demonstrated actions are w_true·s + these offsets.
NOISE = ((0.1, -0.1, 0.0), (-0.1, 0.0, 0.1), (0.0, 0.1, -0.1), (0.2, -0.1, 0.0), (0.0, -0.2, 0.1),
         (-0.1, 0.1, 0.1))


def key(login) -> str:
    """The login as it seeds the numbers, and as the grader compares logins: accents dropped,
    lower case, runs of characters other than ``a-z 0-9 . _ @ + -`` turned into ``-``, trimmed
    (the hand-in's naming rule, :func:`lecture5.student.names.safe_name`, in lower case).

    >>> key(" Zoë O'Brien "), key("JDoe"), key("  ")
    ('zoe-o-brien', 'jdoe', '')
    """
    plain = "".join(c for c in unicodedata.normalize("NFKD", str(login)) if not unicodedata.combining(c))
    return re.sub(r"[^A-Za-z0-9._@+-]+", "-", plain.strip()).strip("-.").lower()


def _on_binder(environ) -> bool:
    return any(environ.get(v) for v in _BINDER)


def read_login_file(folder=None) -> str:
    """The login remembered in ``folder``/:data:`LOGIN_FILE` (default: the current folder), or ``""``."""
    path = Path(folder or ".") / LOGIN_FILE
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    return lines[0] if lines and key(lines[0]) else ""


def source(environ=None, folder=None) -> tuple[str, str]:
    """``(login, where it came from)``; ``("", "")`` when no login is set anywhere.

    >>> source({"LECTURE5_STUDENT": "alice", "JUPYTERHUB_USER": "bob"})
    ('alice', 'LECTURE5_STUDENT')
    >>> source({"JUPYTERHUB_USER": "bob"}, folder="/nonexistent")
    ('bob', 'JUPYTERHUB_USER')
    >>> source({"JUPYTERHUB_USER": "x1y2", "BINDER_REQUEST": "v2/gh/o/r"}, folder="/nonexistent")
    ('', '')
    """
    environ = os.environ if environ is None else environ
    value = str(environ.get(STUDENT_VAR, "")).strip()
    if key(value):
        return value, STUDENT_VAR
    value = str(environ.get(HUB_VAR, "")).strip()
    if key(value) and not _on_binder(environ):
        return value, HUB_VAR
    value = read_login_file(folder)
    if value:
        return value, LOGIN_FILE
    return "", ""


def student(environ=None, folder=None) -> str:
    """The login that sets this student's numbers (``l5.student()``), ``""`` if none is set.

    See the module's docstring for the order it is read in.
    """
    return source(environ, folder)[0]


def remember(login: str, folder=None) -> Path:
    """Write ``login`` into ``folder``/:data:`LOGIN_FILE` (default: the current folder); its path.

    Raises ``ValueError`` for a login without a letter or digit.
    """
    login = str(login).strip()
    if not key(login):
        raise ValueError(f"a login needs at least one letter or digit, got {login!r}")
    path = Path(folder or ".") / LOGIN_FILE
    path.write_text(f"{login}\n# written by l5.login(): the login that sets your personal numbers and "
                    "names your hand-in\n", encoding="utf-8")
    return path


@dataclass(frozen=True)
class Numbers:
    """One student's parameters of one item: ``values`` by name, also as attributes (``n.gamma``)."""

    item: str
    login: str
    values: dict = field(default_factory=dict)

    def __getattr__(self, name):
        values = self.__dict__.get("values", {})
        if name in values:
            return values[name]
        raise AttributeError(f"the personal numbers of {self.__dict__.get('item')!r} have no {name!r}; "
                             f"they have {', '.join(sorted(values))}")

    def text(self) -> str:
        """The parameters as the printout writes them."""
        return _describe(self.item, self.values)

    def line(self) -> str:
        """``Your numbers (alice) for corridor: …``."""
        return f"Your numbers ({self.login}) for {self.item}: {self.text()}"


def _describe(item: str, values: dict) -> str:
    if item == "trajectory":
        names = {"R": "right", "S": "stay", "L": "left"}
        return (f"P(right) = {values['p_right']:g}, P(stay) = {values['p_stay']:g}, P(left) = {values['p_left']:g}; "
                f"actions {', '.join(names[a] for a in values['actions'])}")
    if item == "round":
        last = values["start"] + values["kicked"] - 1
        return (f"H = {values['horizon']} steps, a kick of {values['kick']:+g} rad/s on steps {values['start']} to "
                f"{last}, none on the others")
    if item == "least_squares":
        pairs = ", ".join(f"(s={s:g}, a={a:g})" for s, a in zip(values["s"], values["a"]))
        return f"demonstrations {pairs}"
    spec = ITEMS[item]
    return ", ".join(spec.words[k].format(v=values[k]) for k in spec.grids if spec.words[k])


def _draw(item: str, login_key: str) -> dict:
    spec = ITEMS[item]
    for attempt in range(64):
        digest = hashlib.sha256(f"lecture5-personal:{item}:{login_key}:{attempt}".encode()).digest()
        values, offset = {}, 0
        for name, grid in spec.grids.items():
            values[name] = grid[int.from_bytes(digest[offset:offset + 4], "big") % len(grid)]
            offset += 4
        if spec.valid is None or spec.valid(values):
            return values
    raise RuntimeError(f"no valid draw for {item}")  # pragma: no cover - the grids make this impossible


def _derived(item: str, values: dict) -> dict:
    """The values a student reads, built from the draw (a pattern's actions, a data set)."""
    if item == "trajectory":
        return {"p_right": values["p_right"], "p_stay": values["p_stay"],
                "p_left": round(1 - values["p_right"] - values["p_stay"], 6), "actions": PATTERNS[values["pattern"]]}
    if item == "least_squares":
        s = values["s"]
        a = tuple(round(values["w_true"] * x + e, 2) for x, e in zip(s, NOISE[values["noise"]]))
        return {"s": s, "a": a}
    if item == "round":
        kicks = tuple(values["kick"] if values["start"] <= t < values["start"] + values["kicked"] else 0.0
                      for t in range(values["horizon"]))
        return dict(values, kicks=kicks)
    return dict(values)


def numbers(item: str, login=None) -> Numbers:
    """The personal parameters of ``item`` for ``login`` (default: :func:`student`).

    Raises :class:`NoLogin` when no login is set, ``KeyError`` for an unknown item.
    """
    if item not in ITEMS:
        raise KeyError(f"no personal item {item!r}; the items are {', '.join(ITEMS)}")
    login = student() if login is None else str(login).strip()
    if not key(login):
        raise NoLogin(HOW_TO_LOGIN)
    return Numbers(item, key(login), _derived(item, _draw(item, key(login))))


def show(item: str) -> Numbers | None:
    """Print ``Your numbers (alice) for <item>: …`` and return them; without a login, print how
    to set one and return None (never a traceback)."""
    try:
        mine_ = numbers(item)
    except NoLogin:
        print(HOW_TO_LOGIN)
        return None
    print(mine_.line())
    return mine_


def mine(item: str) -> Numbers:
    """The running student's numbers of ``item`` for a check: :func:`numbers`, or :class:`NoLogin`."""
    return numbers(item)
