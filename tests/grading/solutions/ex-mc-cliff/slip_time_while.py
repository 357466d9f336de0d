def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    total = 0.0
    total_sq = 0.0
    for episode in range(n_episodes):
        step = 1
        while step <= horizon and rng.random() >= epsilon:
            step += 1
        c = horizon - step + 1 if step <= horizon else 0    # every step from the slip on costs 1
        total += c
        total_sq += c * c
    mean = total / n_episodes
    var = max(total_sq / n_episodes - mean ** 2, 0.0) * n_episodes / (n_episodes - 1)
    return mean, (var / n_episodes) ** 0.5
