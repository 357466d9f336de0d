"""Plausible wrong answers for 00_hallway; each must score less than full marks."""

_HEAD = 'def trip_score(gamma, start=0):\n    """Discounted score of walking right from tile `start` to the dock."""\n'

WRONG = {
    "exponent-starts-at-1": {"ex-trip-score": _HEAD + (
        "    rewards = [-0.1] * (4 - start) + [1.0]\n"
        "    return sum(gamma ** (t + 1) * r for t, r in enumerate(rewards))\n")},
    "dock-move-also-costs": {"ex-trip-score": _HEAD + (
        "    rewards = [-0.1] * (4 - start) + [1.0 - 0.1]\n"
        "    return sum(gamma ** t * r for t, r in enumerate(rewards))\n")},
    "counts-tiles-not-moves": {"ex-trip-score": _HEAD + (
        "    rewards = [-0.1] * (5 - start) + [1.0]\n"
        "    return sum(gamma ** t * r for t, r in enumerate(rewards))\n")},
    "ignores-start": {"ex-trip-score": _HEAD + (
        "    rewards = [-0.1] * 4 + [1.0]\n"
        "    return sum(gamma ** t * r for t, r in enumerate(rewards))\n")},
    "calls-the-library": {"ex-trip-score": _HEAD + (
        "    from lecture5 import returns\n"
        "    return returns.go_return(gamma, start)\n")},
    "break-even-of-six-moves": {"ex-break-even": "gamma_break_even = 0.806\n"},
    "break-even-from-tile-1": {"ex-break-even": (
        "gamma_break_even = None\n"
        "lo, hi = 0.0, 1.0\n"
        "for _ in range(50):\n"
        "    mid = (lo + hi) / 2\n"
        "    lo, hi = (mid, hi) if trip_score(mid, 1) < 0 else (lo, mid)\n"
        "gamma_break_even = hi\n")},
    "coarse-grid": {"ex-break-even": (
        "gamma_break_even = None\n"
        "for g in np.linspace(0, 1, 11):\n"
        "    if trip_score(g) >= 0:\n"
        "        gamma_break_even = g\n"
        "        break\n")},
    "read-off-the-slider": {"ex-break-even": "gamma_break_even = 0.71\n"},
    "quiz-a": {"q-chapter0": 'answer = "a"\n'},
    "quiz-d": {"q-chapter0": 'answer = "d"\n'},
}

# A prediction is graded for commitment: any option earns its point, so only a non-answer loses it.
WRONG.update({
    "prediction-two-options": {"q-predict-closer": 'answer_prediction = "b or c"'},
    "prediction-no-such-option": {"q-predict-closer": 'answer_prediction = "e"'},
    "prediction-a-number": {"q-predict-closer": 'answer_prediction = 2'},
})
