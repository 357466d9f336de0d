"""Plausible wrong answers for 02_policy_trajectory; each must score less than full marks."""

_HEAD = ('def sample_trajectory(mdp, policy, start, horizon, rng):\n'
         '    """The states s_0, ..., s_T that `policy` visits from `start`."""\n')


def _sampler(first="    states = [s]\n", steps="range(horizon)", stop="        if mdp.terminal[s]:\n            break\n",
             action="rng.choice(mdp.n_actions, p=policy[s])"):
    return _HEAD + (
        "    s = start\n"
        f"{first}"
        f"    for _ in {steps}:\n"
        f"{stop}"
        f"        a = {action}\n"
        "        s = int(rng.choice(mdp.n_states, p=mdp.P[s, a]))\n"
        "        states.append(s)\n"
        "    return states\n")


_P_HAT = ("p_hat = None\n"
          "rng = np.random.default_rng(7)\n"
          "ends = [sample_trajectory(mdp, {policy}, 3, {horizon}, rng)[-1] for _ in range(2000)]\n"
          "p_hat = sum(1 for s in ends if s == 5) / 2000\n")

_OTHER = "_o = l5.personal.numbers(\"trajectory\", \"classmate-bob\")   # a classmate's numbers\n"

WRONG = {
    "policy-columns-swapped": {"ex-policy-08": (
        "policy_08 = np.zeros((6, 3))\npolicy_08[:5, 0] = 0.8\npolicy_08[:5, 2] = 0.2\npolicy_08[5, 1] = 1.0\n")},
    "policy-dock-row-like-the-others": {"ex-policy-08": (
        "policy_08 = np.zeros((6, 3))\npolicy_08[:, 0] = 0.2\npolicy_08[:, 2] = 0.8\n")},
    "policy-weight-on-stay": {"ex-policy-08": (
        "policy_08 = np.zeros((6, 3))\npolicy_08[:5, 0] = 0.2\npolicy_08[:5, 1] = 0.8\npolicy_08[5, 1] = 1.0\n")},
    "no-start-state": {"ex-sample-trajectory": _sampler(first="    states = []\n")},
    "ignores-the-dock": {"ex-sample-trajectory": _sampler(stop="")},
    "one-step-short": {"ex-sample-trajectory": _sampler(steps="range(horizon - 1)")},
    "most-likely-action": {"ex-sample-trajectory": _sampler(action="int(np.argmax(policy[s]))")},
    "global-numpy-random": {"ex-sample-trajectory": _sampler(
        action="np.random.choice(mdp.n_actions, p=policy[s])")},
    "calls-the-library": {"ex-sample-trajectory": _HEAD + (
        "    return l5.rollout(mdp, policy, start, horizon, rng).states.tolist()\n")},
    "p-hat-horizon-3": {"ex-p-hat": _P_HAT.format(policy="pi", horizon=3)},
    "p-hat-swapped-policy": {"ex-p-hat": _P_HAT.format(policy="pi[:, ::-1]", horizon=4)},
    "p-hat-typed-exact": {"ex-p-hat": "p_hat = 0.8448\n"},
    "quiz-a": {"q-chapter2": 'answer = "a"\n'},
    "quiz-d": {"q-chapter2": 'answer = "d"\n'},
    # Exercise 2.4, now yours: the lecture's robot, a classmate's numbers, the usual slips
    "mine-the-lecture-robot": {"q-my-trajectory": "p_traj_mine = 0.8 ** 3 * 0.2"},
    "mine-a-classmates-numbers": {"q-my-trajectory": _OTHER + "_pi = {'R': _o.p_right, 'S': _o.p_stay, 'L': _o.p_left}\n"
                                  "p_traj_mine = float(np.prod([_pi[a] for a in _o.actions]))"},
    "mine-added-not-multiplied": {"q-my-trajectory": "_pi = {'R': mine.p_right, 'S': mine.p_stay, 'L': mine.p_left}\n"
                                  "p_traj_mine = sum(_pi[a] for a in mine.actions)"},
    "mine-p-right-every-step": {"q-my-trajectory": "p_traj_mine = mine.p_right ** len(mine.actions)"},
}
