"""Behavior cloning by least squares: features, the fit, and the cloned policy's actions.

Behavior cloning treats expert (state, action) pairs as a labelled data set and
fits a policy by supervised regression. With a linear policy π(s) = φ(s) · w it
is ordinary least squares:

    w* = argmin_w ‖Φ w − a‖²,

where row i of Φ is the feature vector φ(s_i) of demo state i and a_i is the
expert's action there. No reward appears anywhere: BC is not RL.

The lane-keeping world whose expert provides the demonstrations is
:mod:`lecture5.lane`. Pure numpy: no matplotlib, no widgets.
"""

from __future__ import annotations

import numpy as np

from ._validate import lane_states

__all__ = ["fit_bc", "predict", "lane_features", "LANE_FEATURES", "CLONE_FAULTS", "faulty_clone_actions",
           "mystery_clones"]

#: Names of the lane-keeping features φ(s), in column order.
LANE_FEATURES = ("offset", "heading", "bias")


def fit_bc(states, actions) -> np.ndarray:
    """Least-squares behavior cloning: w = argmin_w ‖states @ w − actions‖².

    Solved with :func:`numpy.linalg.lstsq`, which also handles rank-deficient
    features (it returns the minimum-norm solution).

    Parameters
    ----------
    states : array_like, shape (N, d)
        One row of features φ(s_i) per demonstrated state.
    actions : array_like, shape (N,) or (N, k)
        The expert's action in each state.

    Returns
    -------
    w : ndarray, shape (d,) or (d, k)

    Raises
    ------
    ValueError
        If ``states`` is not a non-empty 2-D array, if ``actions`` has another
        number of rows, or if either holds NaN or inf.

    Examples
    --------
    >>> X = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    >>> fit_bc(X, X @ np.array([2.0, -1.0])).round(6)
    array([ 2., -1.])
    """
    X = np.asarray(states, dtype=float)
    y = np.asarray(actions, dtype=float)
    if X.ndim != 2 or X.shape[0] == 0:
        raise ValueError(f"states must be a 2-D array of shape (N, d) with N >= 1; got shape {X.shape}")
    if y.ndim not in (1, 2) or y.shape[0] != X.shape[0]:
        raise ValueError(
            f"actions must have shape (N,) or (N, k) with N = {X.shape[0]} rows like states; got shape {y.shape}")
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(y))):
        raise ValueError("states and actions must be finite numbers; got NaN or inf")
    w, *_ = np.linalg.lstsq(X, y, rcond=None)
    return w


def predict(states, w) -> np.ndarray:
    """The cloned policy's actions π(s) = states @ w, for feature rows ``states``.

    Raises
    ------
    ValueError
        If the number of feature columns does not match the length of ``w``.

    Examples
    --------
    >>> predict([[1.0, 2.0]], np.array([0.5, 0.25]))
    array([1.])
    """
    X = np.atleast_2d(np.asarray(states, dtype=float))
    w = np.asarray(w, dtype=float)
    if X.shape[-1] != w.shape[0]:
        raise ValueError(f"states have {X.shape[-1]} feature columns but w has {w.shape[0]} weights; "
                         "build the features with the same function used for the fit")
    return X @ w


def lane_features(states) -> np.ndarray:
    """Features φ(s) = (offset, heading, 1) of lane-keeping states, shape (N, 3).

    The constant column lets a linear policy hold a steady counter-steer
    against the crosswind.

    Examples
    --------
    >>> lane_features([[0.1, -0.2]])
    array([[ 0.1, -0.2,  1. ]])
    """
    S = lane_states(states)
    return np.column_stack([S, np.ones(S.shape[0])])


# -- chapter 6's diagnosis figure: three clones, one of them fit right ---------------------

#: The fits of chapter 6's diagnosis figure, by what is wrong with them: ``"none"`` (the
#: least-squares clone on (offset, heading, 1)), ``"bias"`` (fit and predicted without the
#: column of ones) and ``"swap"`` (fit right, but predicted with the offset and heading
#: columns exchanged).
CLONE_FAULTS = ("none", "bias", "swap")

#: Which fit each panel of :func:`mystery_clones` shows (panels A, B, C): not the order above.
_MYSTERY = ("swap", "none", "bias")


def faulty_clone_actions(states, actions, fault: str) -> np.ndarray:
    """The steering on ``states`` of a linear clone fit on ``(states, actions)`` with one ``fault``.

    * ``"none"``: w = argmin ‖Φ w − a‖² with Φ = (offset, heading, 1), prediction Φ w;
    * ``"bias"``: the same without the column of ones, so no constant steering is possible;
    * ``"swap"``: the right w, but predicted as Φ' w with Φ' = (heading, offset, 1).

    Parameters
    ----------
    states : array_like, shape (N, 2), columns (offset, heading)
    actions : array_like, shape (N,)
    fault : one of :data:`CLONE_FAULTS`

    Returns
    -------
    ndarray, shape (N,)

    Examples
    --------
    >>> S = np.array([[0.1, 0.0], [0.0, 0.1], [0.2, 0.1], [-0.1, 0.05]])
    >>> a = S @ np.array([-0.4, -2.8]) - 0.3
    >>> faulty_clone_actions(S, a, "none").round(6).tolist() == a.round(6).tolist()
    True
    >>> bool(np.allclose(faulty_clone_actions(S, a, "swap"), S[:, ::-1] @ [-0.4, -2.8] - 0.3))
    True
    """
    if fault not in CLONE_FAULTS:
        raise ValueError(f"fault must be one of {CLONE_FAULTS}; got {fault!r}")
    Phi = lane_features(states)
    if fault == "bias":
        w = fit_bc(Phi[:, :2], actions)
        return predict(Phi[:, :2], w)
    w = fit_bc(Phi, actions)
    return predict(Phi[:, [1, 0, 2]] if fault == "swap" else Phi, w)


def mystery_clones(states, actions) -> tuple:
    """The steering of three clones of chapter 6's diagnosis figure, panels A, B and C.

    Each is :func:`faulty_clone_actions` with one of :data:`CLONE_FAULTS`; which one each
    panel shows is for the student to work out from the figure.

    Returns
    -------
    tuple of three ndarrays, shape (N,) each

    Examples
    --------
    >>> S = np.array([[0.1, 0.0], [0.0, 0.1], [0.2, 0.1], [-0.1, 0.05]])
    >>> [p.shape for p in mystery_clones(S, S @ [-0.4, -2.8] - 0.3)]
    [(4,), (4,), (4,)]
    """
    return tuple(faulty_clone_actions(states, actions, fault) for fault in _MYSTERY)
