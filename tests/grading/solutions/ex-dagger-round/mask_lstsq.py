def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    y, heading = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    y, heading = y[:, :-1], heading[:, :-1]               # s_0 .. s_(H-1): the states it steered from
    keep = np.abs(y) <= l5.lane.CLIFF_OFFSET
    new_states = np.stack([y[keep], heading[keep]], axis=1)
    S = np.vstack([states, new_states])
    A = np.concatenate([actions, expert(new_states)])
    X = np.column_stack([S, np.ones(len(S))])
    w_new = np.linalg.lstsq(X, A, rcond=None)[0]
    return w_new, S, A
