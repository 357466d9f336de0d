def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    slips = rng.random((n_episodes, horizon)) < epsilon
    lost = np.cumsum(slips, axis=1) > 0        # off from the first slip on
    per_episode = lost.sum(axis=1)
    m = per_episode.mean()
    se = per_episode.std(ddof=1) / n_episodes ** 0.5
    return float(m), float(se)
