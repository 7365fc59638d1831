# The true disturbance's frequency ω while the observers' model stays at 5 rad/s: the true exosystem is the
# timeline's (from the first step, mismatch/true_disturbance.yaml), the model is disturbance.W. docs/sweeps.md.
name: a4d-frequency-mismatch
scenarios: [mismatch/robust.yaml, mismatch/dobc.yaml]
grid:
  omega: [0.5, 1, 2, 4, 4.5, 5, 5.5, 6, 10, 20, 40]
set:
  timeline[1].disturbance.W[1][2]: omega
  timeline[1].disturbance.W[2][1]: -omega
units: {omega: rad/s}
