"""Plausible wrong answers for 09_dagger_preview; each must score less than full marks."""

_DEF = "def dagger_round(w, states, actions, kicks, expert):\n"
_ROLLOUT = ("    offsets, headings = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)\n"
            "    offsets, headings = offsets[:, :-1], headings[:, :-1]\n"
            "    on_road = np.abs(offsets) <= l5.lane.CLIFF_OFFSET\n"
            "    visited = np.column_stack([offsets[on_road], headings[on_road]])\n")
_FIT = ("    w_new = l5.fit_bc(l5.lane_features(states_new), actions_new)\n"
        "    return w_new, states_new, actions_new\n")
_AGGREGATE = ("    states_new = np.concatenate([states, visited])\n"
              "    actions_new = np.concatenate([actions, expert(visited)])\n")


def _round(rollout=_ROLLOUT, aggregate=_AGGREGATE, fit=_FIT):
    return _DEF + rollout + aggregate + fit


def _lab(body):
    return ("world = l5.cliffwalk.make_world(0)\n"
            "epsilon, n_rounds, n_episodes, seed = 0.05, 4, 20, 10\n"
            "rng = np.random.default_rng(seed)\n"
            "w, states, actions = world.w_clone, world.demos.states, world.demos.actions\n"
            "lab_weights, lab_sizes = [w], [len(actions)]\n"
            "for _ in range(n_rounds):\n"
            f"{body}"
            "    lab_weights.append(w)\n"
            "    lab_sizes.append(len(actions))\n")


_MY_ROUND = ("my_kicks = np.array([my_round.kicks])\n"
             "w_mine, states_mine, actions_mine = dagger_round(world.w_clone, world.demos.states, "
             "world.demos.actions, my_kicks, l5.expert_action)\n")
_OTHER = ("_o = l5.personal.numbers(\"round\", \"classmate-bob\")   # a classmate's numbers\n"
          "_wo, _So, _Ao = dagger_round(world.w_clone, world.demos.states, world.demos.actions, "
          "np.array([_o.kicks]), l5.expert_action)\n")

_KICKS = "    kicks = l5.cliffwalk.kick_schedule(epsilon, l5.lane.HORIZON, n_episodes, rng=rng)\n"

WRONG = {
    # Exercise 9.1: one round
    "replace-instead-of-aggregate": {"ex-dagger-round": _round(aggregate=(
        "    states_new = visited\n"
        "    actions_new = expert(visited)\n"))},
    "label-with-the-clones-own-action": {"ex-dagger-round": _round(aggregate=(
        "    states_new = np.concatenate([states, visited])\n"
        "    actions_new = np.concatenate([actions, l5.lane_features(visited) @ w])\n"))},
    "roll-out-the-expert-not-the-clone": {"ex-dagger-round": _round(rollout=_ROLLOUT.replace(
        "rollout_offsets(l5.LanePolicy.linear(w), kicks)", "rollout_offsets(l5.LanePolicy.expert(), kicks)"))},
    "always-label-with-l5-expert-action": {"ex-dagger-round": _round(aggregate=(
        "    states_new = np.concatenate([states, visited])\n"
        "    actions_new = np.concatenate([actions, l5.expert_action(visited)])\n"))},
    "forgets-to-refit": {"ex-dagger-round": _round(fit="    return w, states_new, actions_new\n")},
    "refits-on-the-new-pairs-only": {"ex-dagger-round": _round(fit=(
        "    w_new = l5.fit_bc(l5.lane_features(visited), expert(visited))\n"
        "    return w_new, states_new, actions_new\n"))},
    "labels-the-final-state-too": {"ex-dagger-round": _round(rollout=(
        "    offsets, headings = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)\n"
        "    on_road = np.abs(offsets) <= l5.lane.CLIFF_OFFSET\n"
        "    visited = np.column_stack([offsets[on_road], headings[on_road]])\n"))},
    "labels-the-car-in-the-ditch": {"ex-dagger-round": _round(rollout=(
        "    offsets, headings = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)\n"
        "    visited = np.column_stack([offsets[:, :-1].ravel(), headings[:, :-1].ravel()])\n"))},
    "calls-the-library": {"ex-dagger-round": _DEF + "    return l5.dagger.dagger_round(w, states, actions, kicks, expert)\n"},
    # Exercise 9.2: four rounds from one generator
    "rolls-out-the-old-policy-every-round": {"ex-dagger-lab": _lab(
        _KICKS + "    w, states, actions = dagger_round(world.w_clone, states, actions, kicks, l5.expert_action)\n")},
    "a-fresh-generator-every-round": {"ex-dagger-lab": _lab(
        "    rng = np.random.default_rng(seed)\n" + _KICKS
        + "    w, states, actions = dagger_round(w, states, actions, kicks, l5.expert_action)\n")},
    "every-round-restarts-from-the-demos": {"ex-dagger-lab": _lab(
        _KICKS + "    w, states, actions = dagger_round(w, world.demos.states, world.demos.actions, kicks, "
                 "l5.expert_action)\n")},
    "lab-without-round-zero": {"ex-dagger-lab": _lab(
        _KICKS + "    w, states, actions = dagger_round(w, states, actions, kicks, l5.expert_action)\n")
        + "lab_weights, lab_sizes = lab_weights[1:], lab_sizes[1:]\n"},
    # Exercise 9.3, now yours: the whole episode counted, a classmate's numbers, the usual slips
    "mine-pairs-every-step": {"q-my-pairs": _MY_ROUND + "pairs_mine = my_round.horizon"},
    "mine-pairs-with-s-h": {"q-my-pairs": _MY_ROUND + "pairs_mine = my_round.horizon + 1"},
    "mine-pairs-the-whole-data-set": {"q-my-pairs": _MY_ROUND + "pairs_mine = len(actions_mine)"},
    "mine-pairs-a-classmates-numbers": {"q-my-pairs": _MY_ROUND + _OTHER
                                        + "pairs_mine = len(_Ao) - len(world.demos.actions)"},
    "mine-gain-the-clean-clones": {"q-my-gain": "gain_mine = world.w_clone[0]"},
    "mine-gain-the-heading-gain": {"q-my-gain": "gain_mine = w_mine[1]"},
    "mine-gain-the-lab-clone": {"q-my-gain": "gain_mine = lab_weights[1][0]"},
    "mine-gain-a-classmates-numbers": {"q-my-gain": _OTHER + "gain_mine = _wo[0]"},
    "mine-gain-new-pairs-only": {"q-my-gain": (
        "_new = states_mine[len(world.demos.states):]\n"
        "gain_mine = l5.fit_bc(l5.lane_features(_new), l5.expert_action(_new))[0]")},
    # Chapter question
    "quiz-a": {"q-dagger": 'answer = "a"'},
    "quiz-c": {"q-dagger": 'answer = "c"'},
    "quiz-d-in-brackets": {"q-dagger": 'answer = "(d)"'},
}
