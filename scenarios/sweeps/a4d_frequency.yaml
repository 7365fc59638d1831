# The disturbance's frequency ω, one value written into two entries of W = [[0, ω], [−ω, 0]] (a variable and
# `set:`): the true disturbance and the observers' model change together. docs/sweeps.md.
name: a4d-frequency
scenarios: [../a4d/robust.yaml, ../a4d/dobc.yaml]
grid:
  omega: [0.5, 1, 2, 4, 4.5, 5, 5.5, 6, 10, 20, 40]
set:
  disturbance.W[1][2]: omega
  disturbance.W[2][1]: -omega
units: {omega: rad/s}
