"""Plausible wrong answers for 05_bellman; each must score less than full marks."""

_BB = "def bellman_backup(mdp, policy, V, gamma):\n"
_PE = "def policy_evaluation(mdp, policy, gamma, tol=1e-10):\n"

_OTHER = "_o = l5.personal.numbers(\"{item}\", \"classmate-bob\")   # a classmate's numbers\n"

WRONG = {
    # Exercise 5.1, by hand
    "VB-discounted-dock-reward": {"q-vb": "V_B = 0.9"},
    "VB-terminal-value": {"q-vb": "V_B = 0.0"},
    "VB-dock-worth-one": {"q-vb": "V_B = 1.9"},
    "VA-forgot-gamma": {"q-va": "V_A = 0.9"},
    "VA-discounted-cost": {"q-va": "V_A = 0.81"},
    "VA-from-initial-guess": {"q-va": "V_A = -0.1"},
    # Exercise 5.2, one backup
    "in-place-gauss-seidel": {"ex-backup": _BB + (
        "    V = np.array(V, dtype=float)\n"
        "    for s in range(mdp.n_states):\n"
        "        if mdp.terminal[s]:\n"
        "            V[s] = 0.0\n"
        "            continue\n"
        "        V[s] = sum(policy[s][a] * (mdp.R[s, a] + gamma * mdp.P[s, a] @ V) for a in range(mdp.n_actions))\n"
        "    return V\n")},
    "terminal-not-held": {"ex-backup": _BB + (
        "    r_pi = (policy * mdp.R).sum(axis=1)\n"
        "    P_pi = np.einsum('sa,sat->st', policy, mdp.P)\n"
        "    return r_pi + gamma * P_pi @ np.asarray(V, dtype=float)\n")},
    # assumes the terminal state is the last one (every hallway ends in its dock, the practice MDP too)
    "last-state-is-terminal": {"ex-backup": _BB + (
        "    V = np.asarray(V, dtype=float)\n"
        "    V_new = np.zeros(mdp.n_states)\n"
        "    for s in range(mdp.n_states - 1):\n"
        "        for a in range(mdp.n_actions):\n"
        "            V_new[s] += policy[s][a] * (mdp.R[s, a] + gamma * (mdp.P[s, a] @ V))\n"
        "    return V_new\n")},
    "forgot-gamma": {"ex-backup": _BB + (
        "    r_pi = (policy * mdp.R).sum(axis=1)\n"
        "    P_pi = np.einsum('sa,sat->st', policy, mdp.P)\n"
        "    V_new = r_pi + P_pi @ np.asarray(V, dtype=float)\n"
        "    V_new[mdp.terminal] = 0.0\n"
        "    return V_new\n")},
    "reward-without-policy-weights": {"ex-backup": _BB + (
        "    P_pi = np.einsum('sa,sat->st', policy, mdp.P)\n"
        "    V_new = mdp.R.max(axis=1) + gamma * P_pi @ np.asarray(V, dtype=float)\n"
        "    V_new[mdp.terminal] = 0.0\n"
        "    return V_new\n")},
    "greedy-action-only": {"ex-backup": _BB + (
        "    a = policy.argmax(axis=1)\n"
        "    s = np.arange(mdp.n_states)\n"
        "    V_new = mdp.R[s, a] + gamma * mdp.P[s, a] @ np.asarray(V, dtype=float)\n"
        "    V_new[mdp.terminal] = 0.0\n"
        "    return V_new\n")},
    "modifies-input": {"ex-backup": _BB + (
        "    r_pi = (policy * mdp.R).sum(axis=1)\n"
        "    P_pi = np.einsum('sa,sat->st', policy, mdp.P)\n"
        "    V[:] = r_pi + gamma * P_pi @ V\n"
        "    V[mdp.terminal] = 0.0\n"
        "    return V\n")},
    "calls-library-backup": {"ex-backup": _BB + "    return l5.bellman_backup(mdp, policy, V, gamma)\n"},
    "calls-policy-reward-and-transition": {"ex-backup": _BB + (
        "    V_new = l5.policy_reward(mdp, policy) + gamma * l5.policy_transition(mdp, policy) @ V\n"
        "    V_new[mdp.terminal] = 0.0\n"
        "    return V_new\n")},
    # Exercise 5.3, policy evaluation
    "fixed-five-sweeps": {"ex-policy-eval": _PE + (
        "    V = np.zeros(mdp.n_states)\n"
        "    for _ in range(5):\n"
        "        V = bellman_backup(mdp, policy, V, gamma)\n"
        "    return V\n")},
    "one-sweep-per-state": {"ex-policy-eval": _PE + (
        "    V = np.zeros(mdp.n_states)\n"
        "    for _ in range(mdp.n_states):\n"
        "        V = bellman_backup(mdp, policy, V, gamma)\n"
        "    return V\n")},
    "stop-test-inverted": {"ex-policy-eval": _PE + (
        "    V = np.zeros(mdp.n_states)\n"
        "    while True:\n"
        "        V_new = bellman_backup(mdp, policy, V, gamma)\n"
        "        if np.max(np.abs(V_new - V)) > tol:\n"
        "            return V_new\n"
        "        V = V_new\n")},
    "never-feeds-back": {"ex-policy-eval": _PE + (
        "    V = np.zeros(mdp.n_states)\n"
        "    for _ in range(1000):\n"
        "        V_new = bellman_backup(mdp, policy, V, gamma)\n"
        "        if np.max(np.abs(V_new - V)) < tol:\n"
        "            break\n"
        "    return V_new\n")},
    "calls-library-evaluation": {"ex-policy-eval": _PE + "    return l5.policy_evaluation(mdp, policy, gamma, tol)\n"},
    "calls-evaluate-exact": {"ex-policy-eval": _PE + "    return l5.evaluate_exact(mdp, policy, gamma)\n"},
    "calls-evaluation-sweeps": {"ex-policy-eval": _PE + (
        "    return l5.evaluation_sweeps(mdp, policy, gamma, n_sweeps=2000)[-1]\n")},
    # Chapter question
    # Prediction 5: sweeps of the stochastic policy
    "quiz-a": {"q-ch5": 'answer = "a"'},
    "quiz-b": {"q-ch5": 'answer = "b"'},
    "quiz-value-not-letter": {"q-ch5": "answer = 0.7"},
}

# A prediction is graded for commitment: any option earns its point, so only a non-answer loses it.
WRONG.update({
    "prediction-two-options": {"q-sweeps": 'answer_sweeps = "b or c"'},
    "prediction-no-such-option": {"q-sweeps": 'answer_sweeps = "e"'},
    "prediction-a-number": {"q-sweeps": 'answer_sweeps = 2'},
    # Exercise 5.4, now yours
    "mine-b-the-lectures-chain": {"q-my-sweep-b": "V2_B_mine = 1.0"},
    "mine-b-one-sweep": {"q-my-sweep-b": "V2_B_mine = sweeps.p_right * sweeps.dock_reward + (1 - sweeps.p_right) * sweeps.step_cost"},
    "mine-b-a-classmates-numbers": {"q-my-sweep-b": _OTHER.format(item="sweeps")
                                    + "_v1 = _o.p_right * _o.dock_reward + (1 - _o.p_right) * _o.step_cost\n"
                                    "V2_B_mine = _o.p_right * _o.dock_reward + (1 - _o.p_right) * (_o.step_cost + _o.gamma * _v1)"},
    "mine-a-the-lectures-chain": {"q-my-sweep-a": "V2_A_mine = 0.8"},
    "mine-a-in-place": {"q-my-sweep-a": "_p_r, _c, _g, _R = sweeps.p_right, sweeps.step_cost, sweeps.gamma, sweeps.dock_reward\n"
                        "_v1b = _p_r * _R + (1 - _p_r) * _c\n"
                        "_v2b = _p_r * _R + (1 - _p_r) * (_c + _g * _v1b)\n"
                        "V2_A_mine = _c + _g * (_p_r * _v2b + (1 - _p_r) * _c)"},
    "mine-a-a-classmates-numbers": {"q-my-sweep-a": _OTHER.format(item="sweeps")
                                    + "_v1b = _o.p_right * _o.dock_reward + (1 - _o.p_right) * _o.step_cost\n"
                                    "V2_A_mine = _o.step_cost + _o.gamma * (_o.p_right * _v1b + (1 - _o.p_right) * _o.step_cost)"},
})
