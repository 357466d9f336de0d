"""Speed of the lecture5 maths, each figure a ratio measured side by side in this run.

1. simulate_cliff_cost (vectorized: one geometric draw per episode) against a
   plain-Python loop that flips one ε-coin per step, the model as stated.
2. policy_evaluation (iterative sweeps) against evaluate_exact (one linear
   solve) on a 500-state MDP with a dense random P.
3. The calls a widget makes on every slider move, for a sense of "instant".
4. The library-call spy (lecture5/_spy.py) on chapter 4's graded workload, a student's
   Monte Carlo loop of 1,000 rollouts: bare, under the spy (sys.settrace: called only
   when a Python frame is entered), and under a sys.setprofile spy (called on every C
   call and return too), the way the spy was written before.
5. lecture5.rollout (Python lists and bisect in its step loop, the MDP's tables kept between calls)
   against the same sampling written with numpy.searchsorted per step, as rollout was written
   before: chapter 4's 2,000-episode Monte Carlo estimate, the same trajectories on both sides.

Times are medians over repeats of time.perf_counter(); the two sides of each
ratio are timed in alternation, so both see the same load on a shared machine.
"""

from __future__ import annotations

import os
import random
import statistics
import sys
import time
from pathlib import Path

# One BLAS thread, as on Binder's single CPU; on a shared machine extra BLAS threads
# mostly fight each other and make the linear solve look several times slower.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import lecture5 as l5  # noqa: E402
from _timing import side_by_side as side_by_side_ms  # noqa: E402  (benchmarks/: this script's folder)
from tests.library.test_returns import inverse_cdf_rollout  # noqa: E402  (the rule, written with numpy)


def median_time(fn, repeats):
    times = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def side_by_side(fn_a, fn_b, repeats):
    """Median times of two functions timed in alternation, so both see the same machine load."""
    times_a, times_b = [], []
    result_a = result_b = None
    for _ in range(repeats):
        start = time.perf_counter()
        result_a = fn_a()
        times_a.append(time.perf_counter() - start)
        start = time.perf_counter()
        result_b = fn_b()
        times_b.append(time.perf_counter() - start)
    return (statistics.median(times_a), result_a), (statistics.median(times_b), result_b)


def python_loop_cliff(epsilon, horizon, n_episodes, seed):
    """The model as stated, in plain Python: one coin per step; once off, stay off."""
    rng = random.Random(seed)
    total = 0
    for _ in range(n_episodes):
        off = False
        for _t in range(horizon):
            if not off and rng.random() < epsilon:
                off = True
            if off:
                total += 1
    return total / n_episodes


def bench_cliff():
    epsilon, horizon, n_episodes, n_loop = 0.02, 200, 100_000, 2_000
    exact = l5.expected_cliff_cost(epsilon, horizon)
    (t_vec, (mean, sem)), (t_loop, loop_mean) = side_by_side(
        lambda: l5.simulate_cliff_cost(epsilon, horizon, n_episodes, rng=np.random.default_rng(0)),
        lambda: python_loop_cliff(epsilon, horizon, n_loop, seed=0), 5)
    t_loop_scaled = t_loop / n_loop * n_episodes
    print(f"cliff cost, eps={epsilon}, H={horizon}: exact {exact:.3f}")
    print(f"  simulate_cliff_cost, {n_episodes:,} episodes: {t_vec * 1e3:8.2f} ms "
          f"(mean {mean:.3f} +/- {sem:.3f})")
    print(f"  plain-Python loop over episodes and steps: {t_loop * 1e3:8.1f} ms for {n_loop:,} episodes "
          f"(mean {loop_mean:.3f}), scaled per episode to {n_episodes:,}: {t_loop_scaled * 1e3:8.1f} ms")
    print(f"  speed-up of simulate_cliff_cost over the loop: {t_loop_scaled / t_vec:,.0f}x (target >= 100x)")


def random_mdp(n_states, n_actions, rng):
    P = rng.random((n_states, n_actions, n_states))
    P /= P.sum(axis=2, keepdims=True)
    return l5.TabularMDP(P, rng.normal(size=(n_states, n_actions)))


def bench_evaluation():
    n_states, n_actions, gamma = 500, 4, 0.9
    rng = np.random.default_rng(0)
    mdp = random_mdp(n_states, n_actions, rng)
    policy = rng.dirichlet(np.ones(n_actions), size=n_states)
    (t_iter, V_iter), (t_exact, V_exact) = side_by_side(
        lambda: l5.policy_evaluation(mdp, policy, gamma), lambda: l5.evaluate_exact(mdp, policy, gamma), 7)
    _, history = l5.policy_evaluation(mdp, policy, gamma, return_history=True)
    print(f"policy evaluation, {n_states} states x {n_actions} actions, dense random P, gamma={gamma}:")
    print(f"  policy_evaluation (sweeps to tol 1e-10, {len(history) - 1} sweeps): {t_iter * 1e3:8.2f} ms")
    print(f"  evaluate_exact (one linear solve):                 {t_exact * 1e3:8.2f} ms")
    print(f"  ratio sweeps / exact: {t_iter / t_exact:.2f}x; max |V_sweeps - V_exact| = "
          f"{np.max(np.abs(V_iter - V_exact)):.1e}")


def bench_gamma_one_refusal():
    """γ = 1 on a policy that never terminates: refused up front, not after max_sweeps."""
    mdp = l5.hallway(n_tiles=6)
    stuck = l5.stay_put(mdp)

    def refuse():
        try:
            l5.policy_evaluation(mdp, stuck, 1.0)
        except ValueError:
            return
        raise AssertionError("gamma = 1 with stay_put was not refused")

    t_refuse, _ = median_time(refuse, 51)
    t_sweeps, _ = median_time(lambda: l5.policy_evaluation(mdp, l5.toward_dock(mdp), 1.0), 51)
    print(f"gamma = 1, policy that never terminates: refused in {t_refuse * 1e6:8.1f} us "
          f"(a terminating policy's full evaluation: {t_sweeps * 1e6:8.1f} us)")


def bench_widget_calls():
    mdp = l5.hallway()
    policy = l5.toward_dock(mdp)
    calls = {
        "evaluation_sweeps(hallway, 10 sweeps)": lambda: l5.evaluation_sweeps(mdp, policy, 0.9, 10),
        "policy_evaluation(hallway)": lambda: l5.policy_evaluation(mdp, policy, 0.9),
        "expected_cliff_cost(eps, H = 1..500)": lambda: l5.expected_cliff_cost(0.02, np.arange(1, 501)),
        "simulate_cliff_cost(2,000 episodes)": lambda: l5.simulate_cliff_cost(
            0.02, 200, 2_000, rng=np.random.default_rng(0)),
        "rollout(hallway, 0.8 right / 0.2 left, H=100)": lambda: l5.rollout(
            mdp, np.tile([0.2, 0.0, 0.8], (6, 1)), 0, 100, rng=np.random.default_rng(0)),
    }
    print("per slider move (median of 51 calls):")
    for name, fn in calls.items():
        t, _ = median_time(fn, 51)
        print(f"  {name:48s} {t * 1e6:9.1f} us")


def _profile_spy(fn):
    """The spy as it was written before (lecture5/_spy.py up to December 2026): a sys.setprofile hook."""
    from lecture5 import _spy

    seen = set()

    def spy(frame, event, arg):
        inside = getattr(_spy._INSIDE, "frame", None)
        if event != "call":
            if event == "return" and inside is frame:
                _spy._INSIDE.frame = None
            return
        if inside is not None:
            return
        if frame.f_code in _spy._EXEMPT:
            _spy._INSIDE.frame = frame
            return
        hit = _spy.counts(frame, ("lecture5.evaluation",), ())
        if hit:
            seen.add(hit)

    sys.setprofile(spy)
    try:
        return fn()
    finally:
        sys.setprofile(None)


def bench_spy(repeats=9):
    from lecture5 import _spy

    mdp = l5.hallway(6)
    policy = l5.lean_toward_dock(mdp, 0.8)

    def student_mc_value():   # Exercise 4.1 as a student writes it: one l5.rollout per episode
        rng, total = np.random.default_rng(0), 0.0
        for _ in range(1000):
            rewards = l5.rollout(mdp, policy, 0, 200, rng).rewards
            total += float(np.sum(0.9 ** np.arange(len(rewards)) * rewards))
        return total / 1000

    wall = {name: ms for name, (ms, _) in side_by_side_ms({
        "bare": lambda i: student_mc_value(),
        "traced": lambda i: _spy.library_calls(student_mc_value, modules=("lecture5.evaluation",)),
        "profiled": lambda i: _profile_spy(student_mc_value),
    }, repeats).items()}
    med = {name: statistics.median(ms) / 1e3 for name, ms in wall.items()}
    print(f"library-call spy, a student's mc_value of 1,000 rollouts (median of {repeats}, interleaved):")
    print(f"  bare                                  {med['bare'] * 1e3:8.1f} ms")
    print(f"  under the spy (sys.settrace)          {med['traced'] * 1e3:8.1f} ms   "
          f"{med['traced'] / med['bare']:.2f}x bare")
    print(f"  under a sys.setprofile spy (before)   {med['profiled'] * 1e3:8.1f} ms   "
          f"{med['profiled'] / med['bare']:.2f}x bare, {med['profiled'] / med['traced']:.2f}x the trace spy")


def bench_rollout(repeats=7, episodes=2000):
    mdp = l5.hallway()
    lean = l5.lean_toward_dock(mdp, 0.8)

    def ours():
        rng = np.random.default_rng(0)
        return [l5.rollout(mdp, lean, 0, 100, rng) for _ in range(episodes)]

    def before():   # as rollout was written before: the policy checked, numpy per step, the CDFs per call
        rng = np.random.default_rng(0)
        return [inverse_cdf_rollout(mdp, l5.mdp.check_policy(mdp, lean), 0, 100, rng) for _ in range(episodes)]

    (t_new, trajs), (t_old, refs) = side_by_side(ours, before, repeats)
    same = all([t.states.tolist(), t.actions.tolist(), t.rewards.tolist()] == list(ref)
               for t, ref in zip(trajs, refs))
    print(f"rollout, {episodes} episodes of chapter 4's lean policy: {t_new * 1e3:.1f} ms; written with "
          f"np.searchsorted per step: {t_old * 1e3:.1f} ms; ratio {t_new / t_old:.2f}; same trajectories: {same}")
    if not same:
        raise SystemExit("the two rollouts differ")


def main():
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}, "
          f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}")
    bench_cliff()
    bench_evaluation()
    bench_gamma_one_refusal()
    bench_widget_calls()
    bench_spy()
    bench_rollout()


if __name__ == "__main__":
    main()
