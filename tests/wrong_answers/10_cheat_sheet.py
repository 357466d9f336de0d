"""Plausible wrong answers for 10_cheat_sheet; each must score less than full marks."""

WRONG = {
    # Self-test 1: V(A) in A -> B -> C -> dock at gamma = 0.8
    "chain-stops-at-B": {"st-chain": "V_A = 0.7"},
    "chain-undiscounted": {"st-chain": "V_A = 0.8"},
    "chain-drops-step-costs": {"st-chain": "V_A = 0.64"},
    "chain-arrival-also-costs": {"st-chain": "V_A = 0.40"},
    # Self-test 2: the cart-pushing clone
    "iid-blames-correlation": {"st-iid": 'answer_iid = "b"'},
    "iid-more-of-the-same-data": {"st-iid": 'answer_iid = "c"'},
    "iid-blames-the-loss": {"st-iid": 'answer_iid = "d"'},
    # Self-test 3: position without velocity
    "markov-deterministic-is-enough": {"st-markov": 'answer_markov = "a"'},
    "markov-is-stationarity": {"st-markov": 'answer_markov = "c"'},
    "markov-sensor-noise": {"st-markov": 'answer_markov = "d"'},
    # Self-test 4: gamma = 1 in a continuing task
    "gamma-one-short-sighted": {"st-gamma": 'answer_gamma = "b"'},
    "gamma-one-bounded-rewards-suffice": {"st-gamma": 'answer_gamma = "c"'},
    # Self-test 5: bound of clone A over clone B
    "bound-same-eps-h": {"st-bound": "bound_factor = 1"},
    "bound-horizons-only": {"st-bound": "bound_factor = 40 ** 2 / 10 ** 2"},
    "bound-upside-down": {"st-bound": "bound_factor = (0.04 * 10 ** 2) / (0.01 * 40 ** 2)"},
    # Self-test 6: r_max / (1 - gamma) with rewards in [-1, 2]
    "return-bound-unit-rewards": {"st-return-bound": "G_max = 1 / (1 - 0.8)"},
    "return-bound-from-t1": {"st-return-bound": "G_max = 0.8 * 2 / (1 - 0.8)"},
    "return-bound-interval-width": {"st-return-bound": "G_max = 3 / (1 - 0.8)"},
    # Self-test 7: recordings, no reward, no simulator
    "no-reward-policy-evaluation": {"st-bc-rl": 'answer_bc = "a"'},
    "no-reward-monte-carlo": {"st-bc-rl": 'answer_bc = "c"'},
    "no-reward-nothing-works": {"st-bc-rl": 'answer_bc = "d"'},
    # Self-test 8: where the extra labels go
    "labels-more-expert-drives": {"st-dagger": 'answer_dagger = "b"'},
    "labels-random-far-states": {"st-dagger": 'answer_dagger = "d"'},
    "dagger-answer-as-list": {"st-dagger": 'answer_dagger = ["a"]'},
}
