def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    import numpy.linalg as la

    traj_y, traj_th = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    rows, cols = np.where(np.abs(traj_y[:, : kicks.shape[1]]) <= l5.lane.CLIFF_OFFSET)
    got = np.empty((len(rows), 2))
    got[:, 0] = traj_y[rows, cols]
    got[:, 1] = traj_th[rows, cols]
    S_agg = np.concatenate([states, got])
    A_agg = np.concatenate([actions, expert(got)])
    ones = np.ones((len(S_agg), 1))
    w_agg = la.lstsq(np.hstack([S_agg, ones]), A_agg, rcond=None)[0]
    return w_agg, S_agg, A_agg
