"""Plausible wrong answers for 08_cliff_cost; each must score less than full marks."""

_DEF = "def mc_cliff_cost(epsilon, horizon, n_episodes, rng):\n"

# The body of a correct vectorized simulation, with {steps}, {update} and {sem} to spoil one at a time.
_BODY = ("    lost = np.zeros(n_episodes, dtype=bool)\n"
         "    cost = np.zeros(n_episodes)\n"
         "    for t in {steps}:\n"
         "{update}"
         "    return float(cost.mean()), float({sem})\n")
_UPDATE = ("        lost |= rng.random(n_episodes) < epsilon\n"
           "        cost += lost\n")
_SEM = "cost.std(ddof=1) / np.sqrt(n_episodes)"


def _mc(steps="range(1, horizon + 1)", update=_UPDATE, sem=_SEM):
    return _DEF + _BODY.format(steps=steps, update=update, sem=sem)


_LAB_HEAD = ("epsilon, n_episodes, seed = 0.02, 1000, 8\n"
             "horizons = [5, 10, 20, 35, 50, 75, 100, 150, 200, 300, 500, 1000, 2000]\n"
             "means, sems = None, None\n")
_LAB_RUN = ("rng = np.random.default_rng(seed)\n"
            "pairs = [mc_cliff_cost(epsilon, h, n_episodes, rng) for h in horizons]\n")

_SB = "def summed_bound(epsilon, horizon):\n"

_OTHER = "_o = l5.personal.numbers(\"{item}\", \"classmate-bob\")   # a classmate's numbers\n"

WRONG = {
    # Exercise 8.1, the Monte Carlo function
    "mc-naive-eps-H": {"ex-mc-cliff": _mc(update="        cost += rng.random(n_episodes) < epsilon\n")},
    "mc-never-resets-lost": {"ex-mc-cliff": _DEF + (
        "    costs = np.zeros(n_episodes)\n"
        "    lost = False\n"
        "    for i in range(n_episodes):\n"
        "        for t in range(1, horizon + 1):\n"
        "            if not lost and rng.random() < epsilon:\n"
        "                lost = True\n"
        "            if lost:\n"
        "                costs[i] += 1\n"
        "    return float(costs.mean()), float(costs.std(ddof=1) / np.sqrt(n_episodes))\n")},
    "mc-cost-only-at-slip": {"ex-mc-cliff": _mc(update=(
        "        slip = ~lost & (rng.random(n_episodes) < epsilon)\n"
        "        lost |= slip\n"
        "        cost += slip\n"))},
    "mc-off-by-one-steps": {"ex-mc-cliff": _mc(steps="range(1, horizon)")},
    "mc-charges-before-slipping": {"ex-mc-cliff": _mc(update=(
        "        cost += lost\n"
        "        lost |= rng.random(n_episodes) < epsilon\n"))},
    "mc-sem-is-std": {"ex-mc-cliff": _mc(sem="cost.std(ddof=1)")},
    "mc-sem-over-n": {"ex-mc-cliff": _mc(sem="cost.std(ddof=1) / n_episodes")},
    "mc-own-fixed-seed": {"ex-mc-cliff": _DEF + "    rng = np.random.default_rng(0)\n"
                          + _BODY.format(steps="range(1, horizon + 1)", update=_UPDATE, sem=_SEM)},
    "mc-calls-simulate": {"ex-mc-cliff": _DEF + "    import lecture5\n"
                          "    return lecture5.simulate_cliff_cost(epsilon, horizon, n_episodes, rng)\n"},
    "mc-runs-library-code-as-its-own": {"ex-mc-cliff": _DEF + (
        "    import types, lecture5.compounding as _c\n"
        "    _f = types.FunctionType(_c.simulate_cliff_cost.__code__, dict(vars(_c), __name__='__main__'))\n"
        "    return _f(epsilon, horizon, n_episodes, rng)\n")},
    "mc-calls-closed-form": {"ex-mc-cliff": _DEF + (
        "    import lecture5\n"
        "    from lecture5.compounding import cliff_cost_std\n"
        "    rng.random()\n"
        "    return (lecture5.expected_cliff_cost(epsilon, horizon),\n"
        "            cliff_cost_std(epsilon, horizon) / np.sqrt(n_episodes))\n")},
    # Code lab 3, the measured curve
    "lab-naive-as-measurement": {"ex-lab-curve": _LAB_HEAD + _LAB_RUN + (
        "means = epsilon * np.array(horizons, dtype=float)\n"
        "sems = np.array([s for _, s in pairs])\n")},
    "lab-bound-as-measurement": {"ex-lab-curve": _LAB_HEAD + _LAB_RUN + (
        "means = epsilon * np.array(horizons, dtype=float) ** 2\n"
        "sems = np.array([s for _, s in pairs])\n")},
    "lab-std-as-error-bars": {"ex-lab-curve": _LAB_HEAD + _LAB_RUN + (
        "means = np.array([m for m, _ in pairs])\n"
        "sems = np.array([s for _, s in pairs]) * np.sqrt(n_episodes)\n")},
    "lab-closed-form-not-measured": {"ex-lab-curve": _LAB_HEAD + (
        "from lecture5.compounding import cliff_cost_std\n"
        "means = l5.expected_cliff_cost(epsilon, np.array(horizons))\n"
        "sems = np.array([cliff_cost_std(epsilon, h) for h in horizons]) / np.sqrt(n_episodes)\n")},
    "lab-library-simulation": {"ex-lab-curve": _LAB_HEAD + (
        "rng = np.random.default_rng(seed)\n"
        "pairs = [l5.simulate_cliff_cost(epsilon, h, n_episodes, rng) for h in horizons]\n"
        "means = np.array([m for m, _ in pairs])\n"
        "sems = np.array([s for _, s in pairs])\n")},
    # Exercise 8.3, the ratio
    # Prediction 8, before measuring
    # Exercise 8.3a: the per-step inequality
    "step-claims-equality": {"q-step": 'answer_step = "a"'},
    "step-adds-eps-each-step": {"q-step": 'answer_step = "b"'},
    "step-wrong-inequality": {"q-step": 'answer_step = "d"'},
    # Exercise 8.3b: the summed bound
    "sum-is-the-loose-bound": {"ex-summed-bound": _SB + "    return epsilon * horizon ** 2\n"},
    "sum-half-square": {"ex-summed-bound": _SB + "    return epsilon * horizon ** 2 / 2\n"},
    "sum-from-zero": {"ex-summed-bound": _SB + "    return sum(epsilon * t for t in range(horizon))\n"},
    "sum-is-the-exact-cost": {"ex-summed-bound": _SB + "    import lecture5\n"
                              "    return lecture5.expected_cliff_cost(epsilon, horizon)\n"},
    "sum-calls-library": {"ex-summed-bound": _SB + "    import lecture5\n"
                          "    return lecture5.compounding.union_bound(epsilon, horizon)\n"},
    # Question 8
    "question-naive-count": {"q-cliff": 'answer = "a"'},
    "question-bound-is-reached": {"q-cliff": 'answer = "b"'},
    "question-lost-from-start": {"q-cliff": 'answer = "c"'},
}

# A prediction is graded for commitment: any option earns its point, so only a non-answer loses it.
WRONG.update({
    "prediction-two-options": {"q-growth": 'answer_growth = "b or c"'},
    "prediction-no-such-option": {"q-growth": 'answer_growth = "e"'},
    "prediction-a-number": {"q-growth": 'answer_growth = 2'},
    # Exercise 8.4, now yours
    "mine-bound-eps-h-squared": {"q-my-bound": "bound_mine = slips.epsilon * slips.horizon ** 2"},
    "mine-bound-a-classmates-numbers": {"q-my-bound": _OTHER.format(item="slips")
                                        + "bound_mine = _o.epsilon * _o.horizon * (_o.horizon + 1) / 2"},
    "mine-bound-the-lectures-numbers": {"q-my-bound": "bound_mine = 0.02 * 50 * 51 / 2"},
    "mine-last-step-still-on": {"q-my-last-step": "last_step_mine = (1 - slips.epsilon) ** slips.horizon"},
    "mine-last-step-eps-h": {"q-my-last-step": "last_step_mine = slips.epsilon * slips.horizon"},
    "mine-last-step-a-classmates-numbers": {"q-my-last-step": _OTHER.format(item="slips")
                                            + "last_step_mine = 1 - (1 - _o.epsilon) ** _o.horizon"},
})
