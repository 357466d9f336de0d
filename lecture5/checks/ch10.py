"""Self-checks of chapter 10 (connections and cheat sheet): the self-test across the whole lecture.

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
    """Self-test 2: a cart-pushing clone that is excellent on held-out frames and fails on the floor."""
    check_choice(
        choice, label="Self-test 2", answer="6701885159ff4705",
        feedback={
            "a": "Held-out frames are a sample of the expert's own state distribution, so a small error there "
                 "says nothing about the states the clone reaches itself. Once it drives, its small slips "
                 "carry it to states the demonstrations never covered: the training and test distributions "
                 "are no longer the same.",
            "b": "Neighbouring frames are correlated, but held-out frames of more independent drives would "
                 "still come from the expert's distribution. Where does the clone's own test data come from?",
            "c": "More demonstrations of the same kind fill in the expert's states ever more densely, but the "
                 "clone still drifts to states that no such demonstration visits.",
            "d": "Overfitting would show on the held-out frames, and there the error is tiny. Regularising "
                 "trades a little fit on the expert's states for smoothness; it cannot teach the clone what to "
                 "do on states no run ever visited.",
        })


def check_markov(choice) -> None:
    """Self-test 3: is a drone's position alone a Markov state?"""
    check_choice(
        choice, label="Self-test 3", answer="64b75b5f5a55ecca",
        feedback={
            "a": "Determinism is not the question: even a deterministic world is not Markov in a state that "
                 "leaves out something the next step depends on. What else decides where it goes next?",
            "b": "The same position is reached while climbing and while falling, and the next position "
                 "depends on the velocity, which the position does not contain. The history then carries "
                 "information the state lacks; adding the velocity to the state restores the property.",
            "c": "That is stationarity, a separate property: the rules do not change with time. The Markov "
                 "property asks whether the state alone predicts the next one as well as the history does.",
            "d": "A noisy sensor turns an MDP into a POMDP, but here the position is known exactly. Could two "
                 "visits to the same position still continue differently?",
        })


def check_gamma(choice) -> None:
    """Self-test 4: γ = 1 in a continuing task."""
    check_choice(
        choice, label="Self-test 4", answer="d29562da9a28f421",
        feedback={
            "a": "A continuing task never ends, so with γ = 1 the return of any policy that keeps cleaning now "
                 "and then is an endless sum of +1s, and every such policy scores +∞: the return no longer "
                 "tells them apart. γ < 1 bounds every return by r_max / (1 − γ); γ = 1 is safe only for proper "
                 "policies, which reach a terminal state with probability 1, and a task that never ends has none.",
            "b": "γ = 1 weights every step the same, near or far: the robot becomes as far-sighted as it can "
                 "be. What happens to an endless sum of rewards of +1?",
            "c": "Bounded rewards keep each step finite, not the sum over a task that never ends. Add up +1 "
                 "forever.",
            "d": "Each sweep adds the next +1: at γ = 1 the backup of a state that keeps cleaning is V ← 1 + V, "
                 "which never settles, and no finite V solves it. Chapter 5's sweeps converge because γ < 1 "
                 "shrinks every change by a factor γ.",
        })


def check_bound_ratio(factor) -> None:
    """Self-test 5: the ε·H² bound of clone A (ε = 0.01, H = 40) over that of clone B (ε = 0.04, H = 10)."""
    check_number(
        factor, label="Self-test 5", answer="f6d415e02bc0b447", decimals=2,
        hints={"e1bd384fe5c50fcc": "Both clones make the same number of mistakes per episode, εH, but the "
                                   "bound is ε·H²: a mistake costs more in a longer episode.",
               "f5d0e3a9643b8fd8": "That is the ratio of H² alone; the two clones do not have the same ε.",
               "982bde05efb028de": "Upside down: divide A's bound by B's."},
        otherwise="Compute ε·H² for each clone and divide A's by B's.",
        explanation="A: 0.01 · 40² = 16; B: 0.04 · 10² = 4. At the same εH, the longer episode has the larger "
                    "bound: each of its slips has more steps left to cost.")


def check_return_bound(bound) -> None:
    """Self-test 6: the largest possible |G| for rewards in [−1, 2] at γ = 0.8."""
    check_number(
        bound, label="Self-test 6", answer="846fa0b8226abdc3", decimals=2,
        hints={"6ed38e1497be9f07": "That bound is for rewards of size at most 1. Here the largest reward "
                                   "is 2 in size.",
               "f9f3fc055c7a6cc3": "The sum starts at t = 0, where the weight is γ⁰ = 1, not γ.",
               "ecf8427424d73096": "The bound uses the largest reward in size, not the width of the interval.",
               "d47f7e2eeddc7751": "That is a single reward. Add up all the discounted rewards, forever.",
               "88212b672adafe85": "Multiply by (1 − γ)? The geometric series divides by it."},
        otherwise="Every |r_t| ≤ r_max, so |G| ≤ r_max · Σ_t γ^t. Find r_max and sum the geometric series.",
        explanation="r_max is the largest reward in size, max(|−1|, |2|) = 2, and Σ_t γ^t = 1 / (1 − γ) = 5, so "
                    "|G| ≤ 2 · 5 = 10. Only a robot that collects +2 at every step reaches it; on the other side "
                    "the return can sink no lower than −1 · 5 = −5, so the larger end sets the bound on |G|.")


def check_bc_vs_rl(choice) -> None:
    """Self-test 7: expert recordings, no reward and no simulator: which method of the lecture applies."""
    check_choice(
        choice, label="Self-test 7", answer="daa4a95e87704d7b",
        feedback={
            "a": "Policy evaluation computes V^π from a model: it needs p(s′ | s, a) and r(s, a), and the team "
                 "has neither.",
            "b": "Behavior cloning needs only (state, action) pairs: it regresses the expert's actions on the "
                 "expert's states and never sees a reward. It learns to copy, though, not to improve, and it "
                 "will drift once it meets states the recordings do not cover.",
            "c": "A Monte Carlo estimate averages returns, and a return is a sum of rewards, which the team "
                 "does not have.",
            "d": "One method of this lecture needs no reward at all. Which one learns from the recordings "
                 "alone?",
        })


def check_dagger(choice) -> None:
    """Self-test 8: where 1000 more expert labels help most against compounding error."""
    check_choice(
        choice, label="Self-test 8", answer="a4c0d2ddfdbf4d02",
        feedback={
            "a": "Let the clone drive, have the expert label the states the clone actually reaches, and retrain "
                 "on all the data: the labels then land where the clone's errors take it, and the data set "
                 "becomes a mixture of the demonstrations and of the states every round's clone visited. That "
                 "is DAgger, the first remedy of Lecture 6.",
            "b": "More drives of the expert add states from the expert's own distribution, the one the clone "
                 "already fits well. Where does the clone get lost?",
            "c": "The hand wobble is not what makes the clone drift: even noiseless labels on the expert's "
                 "states leave the clone untrained where its slips take it.",
            "d": "Random states far from the road are states the clone seldom reaches, so most labels are "
                 "spent where they change nothing. Which states does the clone really visit?",
        })
