"""Plausible wrong answers for 01_mdp_tuple; each must score less than full marks."""

_HEAD = 'def hallway_arrays(n_tiles):\n    """P and R of the hallway, built by hand."""\n'


def _body(left_wall="max(s - 1, 0)", order=(0, 1, 2), arrive="1.0 if s + 1 == dock else -0.1",
          stay_reward="0.0", wall_cost="-0.1", dock="    P[dock, :, dock] = 1.0\n", size="n_tiles"):
    lo, st, hi = order
    return _HEAD + (
        f"    n = {size}\n"
        "    dock = n - 1\n"
        "    P = np.zeros((n, 3, n))\n"
        "    R = np.zeros((n, 3))\n"
        "    for s in range(dock):\n"
        f"        if {left_wall} >= 0:\n"
        f"            P[s, {lo}, {left_wall}] = 1.0\n"
        f"        P[s, {st}, s] = 1.0\n"
        f"        P[s, {hi}, s + 1] = 1.0\n"
        f"        R[s, {lo}] = {wall_cost} if s == 0 else -0.1\n"
        f"        R[s, {st}] = {stay_reward}\n"
        f"        R[s, {hi}] = {arrive}\n"
        f"{dock}"
        "    return P, R\n")


WRONG = {
    "left-and-right-swapped": {"ex-hallway-arrays": _body(order=(2, 1, 0))},
    "forgot-the-wall-bump": {"ex-hallway-arrays": _body(left_wall="s - 1")},
    "dock-not-absorbing": {"ex-hallway-arrays": _body(dock="")},
    "arrival-costs-a-step": {"ex-hallway-arrays": _body(arrive="-0.1")},
    "arrival-pays-net-of-cost": {"ex-hallway-arrays": _body(arrive="0.9 if s + 1 == dock else -0.1")},
    "staying-costs": {"ex-hallway-arrays": _body(stay_reward="-0.1")},
    "wall-bump-free": {"ex-hallway-arrays": _body(wall_cost="0.0")},
    "hard-coded-4-tiles": {"ex-hallway-arrays": _body(size="4")},
    "calls-the-library": {"ex-hallway-arrays": _HEAD + (
        "    mdp = l5.hallway(n_tiles=n_tiles)\n"
        "    return mdp.P.copy(), mdp.R.copy()\n")},
    "quiz-a": {"q-chapter1": 'answer = "a"\n'},
    "quiz-b": {"q-chapter1": 'answer = "b"\n'},
}
