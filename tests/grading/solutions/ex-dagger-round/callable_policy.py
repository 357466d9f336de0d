def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    def clone(s):
        s = np.atleast_2d(s)
        return s[:, 0] * w[0] + s[:, 1] * w[1] + w[2]

    offs, heads = l5.cliffwalk.rollout_offsets(l5.LanePolicy.from_rule(clone), kicks)
    steered_from = np.dstack([offs[:, :-1], heads[:, :-1]]).reshape(-1, 2)
    steered_from = steered_from[np.abs(steered_from[:, 0]) <= l5.lane.CLIFF_OFFSET]
    labels = expert(steered_from)
    data_states = np.append(states, steered_from, axis=0)
    data_actions = np.append(actions, labels)
    new_w, *_ = np.linalg.lstsq(l5.lane_features(data_states), data_actions, rcond=None)
    return new_w, data_states, data_actions
