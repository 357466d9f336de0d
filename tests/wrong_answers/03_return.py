"""Plausible wrong answers for 03_return; each must score less than full marks."""

_DEF = "def discounted_return(rewards, gamma):\n"

_OTHER = "_o = l5.personal.numbers(\"{item}\", \"classmate-bob\")   # a classmate's numbers\n"

WRONG = {
    # Exercise 3.1, by hand
    "hand-undiscounted-sum": {"q-return-hand": "G_by_hand = 0.7"},
    "hand-exponent-starts-at-1": {"q-return-hand": "G_by_hand = 0.412"},
    "hand-costs-not-discounted": {"q-return-hand": "G_by_hand = 0.429"},
    "hand-rounded-to-2-decimals": {"q-return-hand": "G_by_hand = 0.46"},
    "hand-as-string": {"q-return-hand": "G_by_hand = '0.458?'"},
    # Exercise 3.2, the function
    "exponent-starts-at-1": {"ex-return": _DEF + "    return sum(gamma ** (t + 1) * r for t, r in enumerate(rewards))\n"},
    "reversed-rewards": {"ex-return": _DEF + "    return sum(gamma ** t * r for t, r in enumerate(list(rewards)[::-1]))\n"},
    "undiscounted-sum": {"ex-return": _DEF + "    return float(sum(rewards))\n"},
    "returns-a-list": {"ex-return": _DEF + "    return [gamma ** t * r for t, r in enumerate(rewards)]\n"},
    "gamma-times-t": {"ex-return": _DEF + "    return sum(gamma * t * r for t, r in enumerate(rewards))\n"},
    "drops-last-reward": {"ex-return": _DEF + "    return sum(gamma ** t * rewards[t] for t in range(len(rewards) - 1))\n"},
    "fails-on-empty": {"ex-return": _DEF + "    import numpy as np\n"
                                            "    r = np.asarray(rewards, dtype=float)\n"
                                            "    return float(r[0] + np.sum(gamma ** np.arange(1, r.size) * r[1:]))\n"},
    "gamma-zero-wrong": {"ex-return": _DEF + "    import numpy as np\n"
                                              "    r = np.asarray(rewards, dtype=float)\n"
                                              "    if gamma == 0:\n        return 0.0\n"
                                              "    return float(np.sum(gamma ** np.arange(r.size) * r))\n"},
    "calls-the-library": {"ex-return": _DEF + "    import lecture5\n"
                                               "    return lecture5.discounted_return(rewards, gamma)\n"},
    "calls-discount-weights": {"ex-return": _DEF + "    import lecture5, numpy as np\n"
                                                    "    w = lecture5.discount_weights(gamma, len(rewards))\n"
                                                    "    return float(w @ np.asarray(rewards, dtype=float))\n"},
    "calls-trajectory-method": {"ex-return": _DEF + "    import lecture5, numpy as np\n"
                                                     "    t = lecture5.Trajectory(np.zeros(len(rewards) + 1, int), np.zeros(len(rewards), int),\n"
                                                     "                            np.asarray(rewards, dtype=float))\n"
                                                     "    return t.discounted_return(gamma)\n"},
    # Chapter question
    "quiz-a": {"q-ch3": 'answer = "a"'},
    "quiz-b": {"q-ch3": 'answer = "b"'},
    "quiz-d-uppercase": {"q-ch3": 'answer = "D"'},
    # Exercise 3.3, now yours
    "mine-the-lectures-corridor": {"q-my-return": "G_mine = 0.458"},
    "mine-a-classmates-numbers": {"q-my-return": _OTHER.format(item="corridor")
                                  + "G_mine = sum(_o.gamma ** t * r for t, r in enumerate([_o.step_cost] * _o.steps + [_o.dock_reward]))"},
    "mine-exponent-starts-at-1": {"q-my-return": "G_mine = sum(corridor.gamma ** (t + 1) * r for t, r in "
                                  "enumerate([corridor.step_cost] * corridor.steps + [corridor.dock_reward]))"},
    "mine-undiscounted": {"q-my-return": "G_mine = corridor.steps * corridor.step_cost + corridor.dock_reward"},
}
