def dagger_round(w, states, actions, kicks, expert):
    """One DAgger round: roll out w, label its on-road states s_0..s_(H-1) with expert, aggregate, refit."""
    offsets, headings = l5.cliffwalk.rollout_offsets(l5.LanePolicy.linear(w), kicks)
    n_episodes, n_steps = kicks.shape
    visited = []
    for e in range(n_episodes):
        for t in range(n_steps):
            if abs(offsets[e, t]) > l5.lane.CLIFF_OFFSET:
                break                                    # off the road: frozen from here on
            visited.append((offsets[e, t], headings[e, t]))
    visited = np.array(visited).reshape(-1, 2)
    all_states = np.concatenate([states, visited])
    all_actions = np.concatenate([actions, expert(visited)])
    return l5.fit_bc(l5.lane_features(all_states), all_actions), all_states, all_actions
