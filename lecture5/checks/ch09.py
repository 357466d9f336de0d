"""Self-checks of chapter 9 (connections and cheat sheet): the self-test across the whole lecture.

One check per item. Answers and known wrong answers are stored only as
:func:`~lecture5.checks.answer_hash` strings; a wrong answer gets a hint that
names the likely slip, a right one gets the explanation. No message contains
the expected value.
"""

from __future__ import annotations

from . import check_choice, check_number

__all__ = ["check_chain_value", "check_iid", "check_markov", "check_gamma", "check_bound_ratio",
           "check_return_bound", "check_bc_vs_rl", "check_dagger", "ITEMS"]

#: grade_id of each item's answer cell → (check function name, points)
ITEMS = {
    "st-chain": ("check_chain_value", 1), "st-iid": ("check_iid", 1), "st-markov": ("check_markov", 1),
    "st-gamma": ("check_gamma", 1), "st-bound": ("check_bound_ratio", 1),
    "st-return-bound": ("check_return_bound", 1), "st-bc-rl": ("check_bc_vs_rl", 1),
    "st-dagger": ("check_dagger", 1),
}


def check_chain_value(V_A) -> None:
    """Self-test 1: V(A) in the chain A → B → C → dock (2 decimals)."""
    check_number(
        V_A, label="Self-test 1", answer="e629ba3c6f4c5ea4", decimals=2,
        hints={
            "c8aec60a614cb684": "That is V(B), the tile next-but-one to the dock. A is one tile further: back up "
                                "once more.",
            "f7b4bd312db9604c": "That is the undiscounted sum of the rewards: each backup multiplies the next "
                                "tile's value by γ.",
            "dbf5095b25ba41a7": "That is the value of C, the tile next to the dock. Back up two more tiles.",
            "eae7274972fe3d25": "You discounted the dock's reward but dropped the step costs: every move that "
                                "does not reach the dock costs −0.1, also the first one.",
            "e54b54c309a74811": "You discounted V(B) but forgot A's own step cost: V(A) = r + γ·V(B), and r = −0.1.",
            "b0b6ac1ddbc087b6": "The move that reaches the dock pays +1.0 and costs nothing extra: do not charge "
                                "−0.1 for it as well.",
            "1cd482dbe104295d": "You added up only the step costs; the dock's +1.0 counts too (discounted).",
        },
        otherwise="Work backward from the dock: V(C) first, then V(B) = −0.1 + γ·V(C), then V(A). "
                  "Round to 2 decimals.",
        explanation="Three Bellman backups, each one tile further from the dock: the reward flows "
                    "backward and shrinks by γ at every step.")


def check_iid(choice) -> None:
    """Self-test 2: which assumption of supervised learning behavior cloning breaks."""
    check_choice(
        choice, label="Self-test 2", answer="78677f1830b86ccb",
        feedback={
            "a": "Noisy labels hurt any regression, but BC fails even with a perfect expert. Think about which "
                 "states the clone is tested on.",
            "b": "Supervised learning promises good test error when test inputs come from the training "
                 "distribution. A clone's own actions choose the states it sees next, so after a slip its "
                 "inputs come from a distribution the expert's demonstrations never covered.",
            "c": "Even a model that can represent the expert exactly drifts once it makes one small error. "
                 "Where do its test inputs come from?",
            "d": "The loss can be perfectly convex (least squares is). The problem is not the optimisation.",
        })


def check_markov(choice) -> None:
    """Self-test 3: what the Markov property says."""
    check_choice(
        choice, label="Self-test 3", answer="f777e739c8096e4d",
        feedback={
            "a": "p(s′ | s, a) depends on the present state and action only. That is why a state can be a "
                 "sufficient summary, and why a value V(s) can be defined per state at all.",
            "b": "That is stationarity, a separate assumption: the rules do not change with t. The Markov "
                 "property limits which past states the next one may depend on.",
            "c": "Under the Markov property the next state may still be random; the property limits what its "
                 "distribution may depend on, not whether there is chance.",
            "d": "That is the opposite: under the Markov property the history adds nothing once you know the "
                 "current state.",
        })


def check_gamma(choice) -> None:
    """Self-test 4: what γ < 1 buys in an infinite-horizon problem."""
    check_choice(
        choice, label="Self-test 4", answer="59d06c854c9efae4",
        feedback={
            "a": "γ does not make the best policy deterministic; it weights rewards over time.",
            "b": "You still need the transitions p to compute values; γ only weights the future.",
            "c": "With |r| ≤ r_max, the discounted sum is at most r_max (1 + γ + γ² + …) = r_max / (1 − γ), so "
                 "every policy has a finite return and two policies can be compared.",
            "d": "It is the other way round: γ^t shrinks with t, so later rewards count less.",
        })


def check_bound_ratio(factor) -> None:
    """Self-test 5: growth of the ε·H² bound when the horizon triples."""
    check_number(
        factor, label="Self-test 5", answer="d6fe2a15e53fda33", decimals=2,
        hints={"5450e1be9b67564e": "That is how ε·H grows, the naive count of mistakes. The bound has H squared.",
               "d49ee0693866290d": "That would be H cubed. The bound is ε·H².",
               "fb8a235b28755163": "You doubled the factor instead of squaring it: in (3H)² the 3 is squared as well.",
               "a8e10320f1d65aff": "Upside down: the longer horizon has the larger bound."},
        otherwise="Write the bound at horizon 3H and divide by the bound at H; ε cancels.",
        explanation="ε·(3H)² / (ε·H²) = 9, and while εH ≪ 1 the model's cost follows this quadratic growth.")


def check_return_bound(bound) -> None:
    """Self-test 6: the largest possible |G| for rewards in [−1, 1] at γ = 0.95."""
    check_number(
        bound, label="Self-test 6", answer="e3b892355a3b04f9", decimals=2,
        hints={"14582ac149259f0d": "That is γ / (1 − γ): the sum starts at t = 0, where the weight is γ⁰ = 1.",
               "70c45be4a82cc54b": "That is 1 − γ. The bound divides by it.",
               "da08aa3b7cb3ed87": "That is a single reward. Add up all the discounted rewards, forever.",
               "846fa0b8226abdc3": "That is the bound for γ = 0.9. Here γ = 0.95."},
        otherwise="Every |r_t| ≤ 1, so |G| ≤ Σ_t γ^t. Sum that geometric series.",
        explanation="Σ_t γ^t = 1 / (1 − γ): a reward of 1 at every step forever is worth 20 of them at once.")


def check_bc_vs_rl(choice) -> None:
    """Self-test 7: what behavior cloning never uses."""
    check_choice(
        choice, label="Self-test 7", answer="09ac960a9be85f7e",
        feedback={
            "a": "The expert's actions are BC's labels: it uses nothing else as a target.",
            "b": "The demonstrated states are BC's inputs.",
            "c": "BC minimizes a loss, for example the squared error between its actions and the expert's.",
            "d": "BC is supervised learning on (state, action) pairs. It never sees r(s, a), so it cannot tell "
                 "a harmless imitation error from a disastrous one — only RL, which optimises the return, can.",
        })


def check_dagger(choice) -> None:
    """Self-test 8: what DAgger changes."""
    check_choice(
        choice, label="Self-test 8", answer="a4c0d2ddfdbf4d02",
        feedback={
            "a": "DAgger runs the clone, has the expert label the states the clone actually reaches, and "
                 "retrains on the growing data set. The training distribution then follows the clone, which is "
                 "exactly the assumption BC broke.",
            "b": "A bigger model fits the expert's states better, but the clone still meets states the "
                 "demonstrations never contained.",
            "c": "Fewer mistakes per step help, but each slip still leaves the clone lost: the cost still grows"
                 " like ε·H² for small εH.",
            "d": "Short episodes hide the problem; the task decides H, not the learner.",
        })
