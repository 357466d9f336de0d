"""Plausible wrong answers for 07_not_iid; each must score less than full marks."""

# Exercise 7.1 fixes the teammate's loop; these are loops that are still wrong, or measure something else.
_HEAD = ("def fixed_fraction(world, epsilon, seed, w=None):\n"
         "    w = world.w_clone if w is None else w\n"
         "    kicks = l5.cliffwalk.kick_schedule(epsilon, rng=np.random.default_rng(seed))\n"
         "    expert_y, expert_th = l5.cliffwalk.rollout_offsets(l5.LanePolicy.expert(), kicks)\n"
         "    y, th = 0.0, 0.0\n"
         "    offsets = [y]\n"
         "    for t in range(len(kicks)):\n")
_STEP = ("        steer = w @ [y, th, 1.0] + kicks[t]\n"
         "        (y, th), = l5.lane.lane_step([[y, th]], steer)\n"
         "        offsets.append(y)\n")


def _mean(loop, tail="    return l5.cliffwalk.fraction_outside(offsets[1:], world.band)\n", call="fixed_fraction(world, 0.1, seed)"):
    return (_HEAD + loop + tail
            + f"mean_fraction_outside = float(np.mean([{call} for seed in range(50)]))\n")


WRONG = {
    # Prediction 7
    # Exercise 7.1: the teammate's loop, fixed or not
    "teammate-loop-unchanged": {"q-mean-fraction": _mean("        y, th = expert_y[t], expert_th[t]\n" + _STEP)},
    "steers-from-expert-state-moves-own-car": {"q-mean-fraction": _mean(
        "        steer = w @ [expert_y[t], expert_th[t], 1.0] + kicks[t]\n"
        "        (y, th), = l5.lane.lane_step([[y, th]], steer)\n"
        "        offsets.append(y)\n")},
    "fixed-but-measures-the-expert": {"q-mean-fraction": _mean(
        "        offsets.append(expert_y[t + 1])\n")},
    "fixed-but-recovery-clone": {"q-mean-fraction": _mean(_STEP, call="fixed_fraction(world, 0.1, seed, world.w_recovery)")},
    "fixed-but-includes-start-state": {"q-mean-fraction": _mean(
        _STEP, tail="    return l5.cliffwalk.fraction_outside(offsets, world.band)\n")},
    "fixed-but-one-episode": {"q-mean-fraction": _HEAD + _STEP
                              + "    return l5.cliffwalk.fraction_outside(offsets[1:], world.band)\n"
                              + "mean_fraction_outside = fixed_fraction(world, 0.1, 0)\n"},
    "fixed-but-wrong-epsilon": {"q-mean-fraction": _mean(_STEP, call="fixed_fraction(world, 0.05, seed)")},
    # Chapter question
    "quiz-a": {"q-ch7": 'answer = "a"'},
    "quiz-b": {"q-ch7": 'answer = "b"'},
    "quiz-c-in-brackets": {"q-ch7": 'answer = "(c)"'},
}

# A prediction is graded for commitment: any option earns its point, so only a non-answer loses it.
WRONG.update({
    "prediction-two-options": {"q-predict-outside": 'answer_prediction = "b or c"'},
    "prediction-no-such-option": {"q-predict-outside": 'answer_prediction = "e"'},
    "prediction-a-number": {"q-predict-outside": 'answer_prediction = 2'},
})
