def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    if epsilon <= 0:
        return 0.0, 0.0
    first_slip = rng.geometric(epsilon, size=n_episodes)     # step of the first slip, 1, 2, ...
    cost = np.clip(horizon - first_slip + 1, 0, None).astype(float)
    return float(np.mean(cost)), float(np.std(cost, ddof=1) / np.sqrt(n_episodes))
