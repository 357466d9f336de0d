import statistics


def mc_cliff_cost(epsilon, horizon, n_episodes, rng):
    """Monte Carlo cost of the cliff model: (mean, standard error) over n_episodes episodes."""
    draws = [steps_off(1, horizon, epsilon, False, rng) for _ in range(n_episodes)]
    avg = statistics.fmean(draws)
    err = statistics.stdev(draws) / n_episodes ** 0.5
    return avg, err


def steps_off(k, H, eps, gone, gen):
    # how many of the steps k..H are spent off the expert's states
    if k > H:
        return 0
    gone = gone or gen.random() < eps
    return int(gone) + steps_off(k + 1, H, eps, gone, gen)
