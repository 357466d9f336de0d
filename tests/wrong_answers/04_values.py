"""Plausible wrong answers for 04_values; each must score less than full marks."""

_DEF = "def mc_value(mdp, policy, start, gamma, n_episodes, rng, horizon=200):\n"

_OTHER = "_o = l5.personal.numbers(\"{item}\", \"classmate-bob\")   # a classmate's numbers\n"

WRONG = {
    "forgets-to-discount": {"ex-mc-value": _DEF + (
        "    total = 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        total += float(l5.rollout(mdp, policy, start, horizon, rng).rewards.sum())\n"
        "    return total / n_episodes\n")},
    "first-reward-only": {"ex-mc-value": _DEF + (
        "    total = 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        total += float(l5.rollout(mdp, policy, start, horizon, rng).rewards[0])\n"
        "    return total / n_episodes\n")},
    "deterministic-policy": {"ex-mc-value": _DEF + (
        "    total = 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        traj = l5.rollout(mdp, l5.toward_dock(mdp), start, horizon, rng)\n"
        "        total += l5.discounted_return(traj.rewards, gamma)\n"
        "    return total / n_episodes\n")},
    "return-not-reset": {"ex-mc-value": _DEF + (
        "    total, G = 0.0, 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        for t, r in enumerate(l5.rollout(mdp, policy, start, horizon, rng).rewards):\n"
        "            G += gamma ** t * r\n"
        "        total += G\n"
        "    return total / n_episodes\n")},
    "exponent-starts-at-1": {"ex-mc-value": _DEF + (
        "    total = 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        rewards = l5.rollout(mdp, policy, start, horizon, rng).rewards\n"
        "        total += sum(gamma ** (t + 1) * r for t, r in enumerate(rewards))\n"
        "    return total / n_episodes\n")},
    "ignores-rng": {"ex-mc-value": _DEF + (
        "    own = np.random.default_rng()\n"
        "    total = 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        total += l5.discounted_return(l5.rollout(mdp, policy, start, horizon, own).rewards, gamma)\n"
        "    return total / n_episodes\n")},
    "one-step-horizon": {"ex-mc-value": _DEF + (
        "    total = 0.0\n"
        "    for _ in range(n_episodes):\n"
        "        total += l5.discounted_return(l5.rollout(mdp, policy, start, 2, rng).rewards, gamma)\n"
        "    return total / n_episodes\n")},
    "calls-evaluate-exact": {"ex-mc-value": _DEF + (
        "    return float(l5.evaluate_exact(mdp, policy, gamma)[start])\n")},
    "exact-plus-noise": {"ex-mc-value": _DEF + (
        "    V = l5.policy_evaluation(mdp, policy, gamma)[start]\n"
        "    return float(V + 1e-3 * rng.standard_normal())\n")},
    "calls-value-sims": {"ex-mc-value": _DEF + (
        "    return float(l5.evaluation.mc_returns(mdp, policy, start, gamma, n_episodes, rng, horizon).mean())\n")},
    "quiz-a": {"q-ch4": 'answer = "a"'},
    "quiz-c": {"q-ch4": 'answer = "c"'},
    "quiz-not-a-string": {"q-ch4": "answer = 2"},
    # Exercise 4.2, now yours
    "mine-the-lectures-chain": {"q-my-chain": "V_A_mine = 0.8"},
    "mine-a-classmates-numbers": {"q-my-chain": _OTHER.format(item="chain")
                                  + "V_A_mine = _o.r_A + _o.gamma * _o.r_B + _o.gamma ** 2 * _o.r_C"},
    "mine-undiscounted": {"q-my-chain": "V_A_mine = chain.r_A + chain.r_B + chain.r_C"},
    "mine-gamma-not-squared": {"q-my-chain": "V_A_mine = chain.r_A + chain.gamma * (chain.r_B + chain.r_C)"},
}
