def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    ys, ths = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    H = kicks.shape[1]
    pairs = [(ys[i, t], ths[i, t]) for i in range(ys.shape[0]) for t in range(H)
             if abs(ys[i, t]) <= l5.lane.CLIFF_OFFSET]
    labelled = np.array(pairs, dtype=float).reshape(len(pairs), 2)
    states_new = np.r_[states, labelled]
    actions_new = np.r_[actions, expert(labelled)]
    w_new = np.linalg.pinv(l5.lane_features(states_new)) @ actions_new
    return w_new, states_new, actions_new
