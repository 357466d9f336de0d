def on_road_states(w, kicks):
    """Rows (offset, heading) of the states s_0..s_(H-1) the clone w steers from, still on the road."""
    off, head = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    off, head = off[:, :-1].ravel(), head[:, :-1].ravel()
    ok = np.abs(off) <= l5.lane.CLIFF_OFFSET
    return np.column_stack([off[ok], head[ok]])


def refit(S, A):
    Phi = np.column_stack([S[:, 0], S[:, 1], np.ones(S.shape[0])])
    return np.linalg.solve(Phi.T @ Phi, Phi.T @ A)


def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    fresh = on_road_states(w, kicks)
    S = np.concatenate((np.asarray(states), fresh), axis=0)
    A = np.concatenate((np.asarray(actions), np.asarray(expert(fresh))))
    return refit(S, A), S, A
