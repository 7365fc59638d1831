# A grid: the robust law's ε against the disturbance amplitude (w(0) = [a, 0]), for a heat map of peak x1;
# DOBC over the same amplitudes (it has no ε: that key is left out of its runs). docs/sweeps.md.
name: a4d-epsilon-amplitude
scenarios: [../a4d/robust.yaml, ../a4d/dobc.yaml]
grid:
  controllers.robust.epsilon: [0.02, 0.05, 0.1, 0.2, 0.3]
  disturbance.w0[1]: [0.25, 0.5, 1.0, 1.5, 2.0]
