import statistics


def cost_from(t, horizon, epsilon, lost, rng):
    """Cost of steps t..horizon of one episode, given whether it is lost already."""
    if t > horizon:
        return 0
    lost = lost or rng.random() < epsilon
    return int(lost) + cost_from(t + 1, horizon, epsilon, lost, rng)


def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    samples = [cost_from(1, horizon, epsilon, False, rng) for _ in range(n_episodes)]
    mean = statistics.fmean(samples)
    sem = statistics.stdev(samples) / n_episodes ** 0.5
    return mean, sem
