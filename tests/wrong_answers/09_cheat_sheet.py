"""Plausible wrong answers for 09_cheat_sheet; each must score less than full marks."""

WRONG = {
    # Self-test 1: V(A) in A -> B -> C -> dock at gamma = 0.8
    "chain-stops-at-B": {"st-chain": "V_A = 0.7"},
    "chain-undiscounted": {"st-chain": "V_A = 0.8"},
    "chain-drops-step-costs": {"st-chain": "V_A = 0.64"},
    "chain-arrival-also-costs": {"st-chain": "V_A = 0.40"},
    # Self-test 2: the broken assumption
    "iid-noisy-labels": {"st-iid": 'answer_iid = "a"'},
    "iid-model-class": {"st-iid": 'answer_iid = "c"'},
    # Self-test 3: Markov property
    "markov-whole-history": {"st-markov": 'answer_markov = "d"'},
    "markov-deterministic-policy": {"st-markov": 'answer_markov = "c"'},
    # Self-test 4: what gamma < 1 buys
    "gamma-later-counts-more": {"st-gamma": 'answer_gamma = "d"'},
    "gamma-no-transitions": {"st-gamma": 'answer_gamma = "b"'},
    # Self-test 5: growth of the bound when H triples
    "bound-linear": {"st-bound": "bound_factor = 3"},
    "bound-cubed": {"st-bound": "bound_factor = 27"},
    "bound-doubled-not-squared": {"st-bound": "bound_factor = 6"},
    # Self-test 6: r_max / (1 - gamma)
    "return-bound-from-t1": {"st-return-bound": "G_max = 0.95 / (1 - 0.95)"},
    "return-bound-one-minus-gamma": {"st-return-bound": "G_max = 1 - 0.95"},
    "return-bound-gamma-0.9": {"st-return-bound": "G_max = 1 / (1 - 0.9)"},
    # Self-test 7: what BC never uses
    "bc-uses-no-loss": {"st-bc-rl": 'answer_bc = "c"'},
    "bc-no-actions": {"st-bc-rl": 'answer_bc = "a"'},
    # Self-test 8: DAgger
    "dagger-bigger-network": {"st-dagger": 'answer_dagger = "b"'},
    "dagger-shorter-episodes": {"st-dagger": 'answer_dagger = "d"'},
    "dagger-answer-as-list": {"st-dagger": 'answer_dagger = ["a"]'},
}
