"""The paper's disturbance observer (13), Section 4 of Guo & Chen (2002), in Python: an implementation of the
built-in observer `kind: disturbance` independent of the C++ one, for a plant whose full state is measured.

    v' = (W + L B0 V)(v - L x) + L (A0 x + B0 u + F01 f01(x, t)),   w_hat = v - L x,   d_hat = V w_hat

Sampled: xi = [x; u; f01(x, t)] held over [t_k, t_k + h), so v_{k+1} = Phi v_k + Gamma xi_k with
[[Phi, Gamma], [0, I]] = expm([[M, G], [0, 0]] h), M = W + L B0 V, G = [L A0 - M L, L B0, L F01] (Van Loan, 1978).
The scenario gives L (its params); A0, B0, F01, f01, W, V and h come from the context (the scenario's model).
"""
import numpy as np

PARAMS = {"L": {"kind": "matrix", "rows": "q", "cols": "n", "description": "observer gain of (13) (LMI (17))"},
          "w_hat0": {"kind": "vector", "size": "q", "optional": True, "description": "initial estimate (default 0)"}}


def expm(a):
    """e^a by scaling and squaring a Taylor series: |a / 2^s|_1 <= 1/2, where 20 terms are exact to rounding."""
    norm = np.linalg.norm(a, 1)
    s = max(0, int(np.ceil(np.log2(norm))) + 1) if norm > 0 else 0
    x = a / 2.0 ** s
    e = term = np.eye(a.shape[0])
    for j in range(1, 21):
        term = term @ x / j
        e = e + term
    for _ in range(s):
        e = e @ e
    return e


class Observer:
    def __init__(self, params, context):
        A0, B0, F01, W, V = (context[k] for k in ("A0", "B0", "F01", "W", "V"))
        self.L, self.V, self.f01, self.n = params["L"], V, context["f01"], context["n"]
        self.w_hat0 = params["w_hat0"] if params["w_hat0"].size else np.zeros(context["q"])
        M = W + self.L @ B0 @ V
        G = np.hstack([self.L @ A0 - M @ self.L, self.L @ B0, self.L @ F01])
        q, r = M.shape[0], G.shape[1]
        block = np.zeros((q + r, q + r))
        block[:q, :q], block[:q, q:] = M, G
        e = expm(block * context["h"])
        self.Phi, self.Gamma = e[:q, :q], e[:q, q:]
        self.v = None            # v_{k-1}
        self.x = self.t = None   # x_{k-1}, t_{k-1}

    def initial(self):
        return self.V @ self.w_hat0, self.w_hat0, np.zeros(self.n)

    def update(self, k, t, x, y, u_previous):
        if self.v is None:
            self.v = self.w_hat0 + self.L @ x   # so that w_hat_0 = v_0 - L x_0
        else:
            xi = np.concatenate([self.x, u_previous, self.f01(self.x, self.t)])
            self.v = self.Phi @ self.v + self.Gamma @ xi
        self.x, self.t = x, t
        w_hat = self.v - self.L @ x
        return self.V @ w_hat, w_hat, x
