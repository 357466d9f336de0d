"""Plausible wrong answers for 07_not_iid; each must score less than full marks."""

_DEF = ('def fraction_outside_band(offsets, low, high):\n'
        '    offsets = np.asarray(offsets, dtype=float)\n')


def _mean(body):
    return ("fractions = []\n"
            "for seed in range(50):\n"
            f"{body}"
            "mean_fraction_outside = float(np.mean(fractions))\n")


WRONG = {
    # Exercise 7.1: fraction_outside_band
    "fraction-inside": {"ex-fraction-outside": _DEF + "    return float(np.mean((offsets >= low) & (offsets <= high)))\n"},
    "count-not-fraction": {"ex-fraction-outside": _DEF + "    return int(np.sum((offsets < low) | (offsets > high)))\n"},
    "symmetric-band": {"ex-fraction-outside": _DEF + "    return float(np.mean(np.abs(offsets) > high))\n"},
    "edges-count-outside": {"ex-fraction-outside": _DEF + "    return float(np.mean((offsets <= low) | (offsets >= high)))\n"},
    "percentage": {"ex-fraction-outside": _DEF + "    return 100.0 * float(np.mean((offsets < low) | (offsets > high)))\n"},
    "only-above-high": {"ex-fraction-outside": _DEF + "    return float(np.mean(offsets > high))\n"},
    "calls-the-library": {"ex-fraction-outside": _DEF + "    return l5.lane.fraction_outside(offsets, (low, high))\n"},
    # Exercise 7.2: the mean over 50 seeds
    "mean-of-recovery-clone": {"q-mean-fraction": _mean(
        "    ep = l5.lane.run_episode(world, 0.1, seed=seed, policy='recovery')\n"
        "    fractions.append(fraction_outside_band(ep.offsets[1:], low, high))\n")},
    "mean-including-start-state": {"q-mean-fraction": _mean(
        "    ep = l5.lane.run_episode(world, 0.1, seed=seed)\n"
        "    fractions.append(fraction_outside_band(ep.offsets, low, high))\n")},
    "single-episode": {"q-mean-fraction": "ep = l5.lane.run_episode(world, 0.1, seed=0)\n"
                                          "mean_fraction_outside = fraction_outside_band(ep.offsets[1:], low, high)\n"},
    "mean-at-wrong-epsilon": {"q-mean-fraction": _mean(
        "    ep = l5.lane.run_episode(world, 0.05, seed=seed)\n"
        "    fractions.append(fraction_outside_band(ep.offsets[1:], low, high))\n")},
    "mean-of-expert": {"q-mean-fraction": _mean(
        "    ep = l5.lane.run_episode(world, 0.1, seed=seed, policy='expert')\n"
        "    fractions.append(fraction_outside_band(ep.offsets[1:], low, high))\n")},
    # Chapter question
    "quiz-a": {"q-ch7": 'answer = "a"'},
    "quiz-b": {"q-ch7": 'answer = "b"'},
    "quiz-c-in-brackets": {"q-ch7": 'answer = "(c)"'},
}
