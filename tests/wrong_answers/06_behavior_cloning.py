"""Plausible wrong answers for 06_behavior_cloning; each must score less than full marks."""

_DEF = ('def fit_clone(states, actions):\n'
        '    states = np.asarray(states, dtype=float)\n'
        '    actions = np.asarray(actions, dtype=float)\n')
_PHI = '    Phi = np.column_stack([states[:, 0], states[:, 1], np.ones(len(states))])\n'

_RMSE = 'Phi_test = np.column_stack([test_states, np.ones(len(test_states))])\n'

_OTHER = "_o = l5.personal.numbers(\"{item}\", \"classmate-bob\")   # a classmate's numbers\n"

WRONG = {
    # Exercise 6.1: fit_clone
    "fit-offset-only": {"ex-fit-clone": _DEF + "    w, *_ = np.linalg.lstsq(states[:, :1], actions, rcond=None)\n"
                                                "    return w\n"},
    "fit-without-bias": {"ex-fit-clone": _DEF + "    w, *_ = np.linalg.lstsq(states, actions, rcond=None)\n"
                                                 "    return w\n"},
    "fit-without-bias-padded": {"ex-fit-clone": _DEF + "    w, *_ = np.linalg.lstsq(states, actions, rcond=None)\n"
                                                        "    return np.append(w, 0.0)\n"},
    "fit-offset-and-bias-only": {"ex-fit-clone": _DEF + "    Phi = np.column_stack([states[:, 0], np.ones(len(states))])\n"
                                                         "    w, *_ = np.linalg.lstsq(Phi, actions, rcond=None)\n"
                                                         "    return np.array([w[0], 0.0, w[1]])\n"},
    "fit-wrong-sign": {"ex-fit-clone": _DEF + _PHI + "    w, *_ = np.linalg.lstsq(Phi, -actions, rcond=None)\n"
                                                      "    return w\n"},
    "fit-bias-first": {"ex-fit-clone": _DEF + "    Phi = np.column_stack([np.ones(len(states)), states])\n"
                                               "    w, *_ = np.linalg.lstsq(Phi, actions, rcond=None)\n"
                                               "    return w\n"},
    "fit-returns-lstsq-tuple": {"ex-fit-clone": _DEF + _PHI + "    return np.linalg.lstsq(Phi, actions, rcond=None)\n"},
    "fit-returns-expert-gains": {"ex-fit-clone": _DEF + "    return np.array([-0.4, -2.8, -0.3])\n"},
    "fit-calls-the-library": {"ex-fit-clone": _DEF + "    return l5.fit_bc(l5.lane_features(states), actions)\n"},
    "fit-ridge-regularised": {"ex-fit-clone": _DEF + _PHI + "    return np.linalg.solve(Phi.T @ Phi + np.eye(3),"
                                                             " Phi.T @ actions)\n"},
    "fit-calls-lane-features": {"ex-fit-clone": _DEF + "    Phi = l5.lane_features(states)\n"
                                                        "    w, *_ = np.linalg.lstsq(Phi, actions, rcond=None)\n"
                                                        "    return w\n"},
    # Exercise 6.2: which clone of the figure has which bug
    "faults-in-the-order-of-the-list": {"q-clone-faults": 'panel_faults = {"A": "bias", "B": "swap", "C": "none"}\n'},
    "faults-bias-and-swap-exchanged": {"q-clone-faults": 'panel_faults = {"A": "bias", "B": "none", "C": "swap"}\n'},
    "faults-correct-one-misread": {"q-clone-faults": 'panel_faults = {"A": "swap", "B": "bias", "C": "none"}\n'},
    "faults-label-used-twice": {"q-clone-faults": 'panel_faults = {"A": "swap", "B": "none", "C": "swap"}\n'},
    "faults-as-a-list": {"q-clone-faults": 'panel_faults = ["swap", "none", "bias"]\n'},
    # Exercise 6.3: the held-out RMSE
    "rmse-on-the-demo-states": {"q-rmse-off-band": "rmse_off_band = float(np.sqrt(np.mean((clone_actions - demos.actions) ** 2)))\n"},
    "rmse-without-sqrt": {"q-rmse-off-band": _RMSE + "rmse_off_band = float(np.mean((Phi_test @ w - expert_on_test) ** 2))\n"},
    "rmse-mean-abs-error": {"q-rmse-off-band": _RMSE + "rmse_off_band = float(np.mean(np.abs(Phi_test @ w - expert_on_test)))\n"},
    "rmse-with-expert-gains": {"q-rmse-off-band": _RMSE + "rmse_off_band = float(np.sqrt(np.mean("
                                                          "(Phi_test @ l5.lane.EXPERT_GAINS - expert_on_test) ** 2)))\n"},
    "rmse-typed-from-demo-scale": {"q-rmse-off-band": "rmse_off_band = 0.01\n"},
    # A wrong 6.1 together with a wrong 6.2 or 6.3: each cell loses its own points
    "fit-wrong-sign-and-faults-exchanged": {
        "ex-fit-clone": _DEF + _PHI + "    w, *_ = np.linalg.lstsq(Phi, -actions, rcond=None)\n    return w\n",
        "q-clone-faults": 'panel_faults = {"A": "bias", "B": "none", "C": "swap"}\n'},
    "fit-bias-first-and-rmse-without-sqrt": {
        "ex-fit-clone": _DEF + "    Phi = np.column_stack([np.ones(len(states)), states])\n"
                               "    w, *_ = np.linalg.lstsq(Phi, actions, rcond=None)\n    return w\n",
        "q-rmse-off-band": _RMSE + "rmse_off_band = float(np.mean((Phi_test @ w - expert_on_test) ** 2))\n"},
    # Chapter question
    "quiz-c": {"q-ch6": 'answer = "c"'},
    "quiz-b": {"q-ch6": 'answer = "b"'},
    "quiz-d-uppercase": {"q-ch6": 'answer = "D"'},
    # Exercise 6.4, now yours
    "mine-ratio-of-sums": {"q-my-weight": "w_mine = sum(demos_mine.a) / sum(demos_mine.s)"},
    "mine-average-ratio": {"q-my-weight": "w_mine = sum(a / s for s, a in zip(demos_mine.s, demos_mine.a)) / 3"},
    "mine-a-classmates-numbers": {"q-my-weight": _OTHER.format(item="least_squares")
                                  + "w_mine = sum(s * a for s, a in zip(_o.s, _o.a)) / sum(s * s for s in _o.s)"},
}
