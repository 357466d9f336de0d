def bellman_backup(mdp, policy, V, gamma):
    """One synchronous sweep V <- r_pi + gamma P_pi V, with terminal states held at 0."""
    values = np.array(V, dtype=float, copy=True)
    expected_next = np.tensordot(mdp.P, values, axes=([2], [0]))      # (S, A)
    backed_up = np.einsum("ij,ij->i", policy, mdp.R + gamma * expected_next)
    backed_up[np.flatnonzero(mdp.terminal)] = 0
    return backed_up
