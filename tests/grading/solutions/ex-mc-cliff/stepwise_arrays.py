def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    on = np.ones(n_episodes, dtype=bool)
    cost = np.zeros(n_episodes)
    t = 0
    while t < horizon:
        on &= rng.random(n_episodes) >= epsilon
        cost[~on] += 1.0
        t += 1
    sem = np.std(cost, ddof=1) / np.sqrt(n_episodes)
    return float(np.mean(cost)), float(sem)
