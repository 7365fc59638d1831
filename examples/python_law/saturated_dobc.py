"""The paper's DOBC with an input limit, written in Python (a dobcsim controller; docs/sdk.md).

    u_k = clip(K x_k - d_hat_k, -u_max, u_max)

Run by dobcsim-py-controller for a scenario controller `component: python:saturated_dobc.py`.
x_k (or x_hat_k) and d_hat_k come from the controller's observer as numpy arrays; update returns u_k.
"""
import numpy as np

PARAMS = {
    "K": {"kind": "matrix", "rows": "m", "cols": "n", "description": "state-feedback gain of the DOBC law (7)"},
    "u_max": {"kind": "number", "unit": "input units", "min": 0.0, "default": 1.0e9,
              "description": "input limit |u_i| <= u_max"},
}


class Law:
    def __init__(self, params, context):
        self.K = np.asarray(params["K"], dtype=float)
        self.u_max = float(params["u_max"])
        if self.u_max <= 0.0:
            raise ValueError("u_max must be positive")
        if context["observer"] == "":
            raise ValueError("this law needs d_hat: give the controller an observer")

    def update(self, k, t, x, d_hat):
        return np.clip(self.K @ x - d_hat, -self.u_max, self.u_max)
