def fit_again(X, U):
    F = np.column_stack([X[:, 0], X[:, 1], np.ones(X.shape[0])])
    return np.linalg.solve(F.T @ F, F.T @ U)


def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    extra = road_visits(w, kicks)
    X = np.concatenate((np.asarray(states), extra), axis=0)
    U = np.concatenate((np.asarray(actions), np.asarray(expert(extra))))
    return fit_again(X, U), X, U


def road_visits(weights, k):
    # where the clone steered from, while still on the road
    ys, hs = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(weights), k)
    ys, hs = ys[:, :-1].ravel(), hs[:, :-1].ravel()
    good = np.abs(ys) <= l5.lane.CLIFF_OFFSET
    return np.column_stack([ys[good], hs[good]])
