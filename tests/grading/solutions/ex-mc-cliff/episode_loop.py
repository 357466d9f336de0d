def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    costs = []
    for _ in range(n_episodes):
        off = False
        cost = 0
        for t in range(horizon):
            if not off and rng.random() < epsilon:
                off = True
            if off:
                cost += 1
        costs.append(cost)
    costs = np.array(costs, dtype=float)
    return costs.mean(), costs.std(ddof=1) / np.sqrt(n_episodes)
