# Robust law against DOBC on the A4D over the paper's uncertainty (|F(t)| ≤ 1 on the (3,2) entry, a seeded
# piecewise-constant realisation per run), the unknown disturbance amplitude and phase (w(0) on a circle of radius
# 0.5..1.5), and the initial state. Each draw is run under both controllers (paired). docs/sweeps.md.
name: a4d-uncertainty
scenarios: [robust.yaml, dobc.yaml]
seed: 2002
sample:
  count: 500
  keys:
    plant.f01[1].seed: {integers: [1, 1000000000]}
    disturbance.w0[1]: {uniform: [-1.5, 1.5]}
    disturbance.w0[2]: {uniform: [-1.5, 1.5]}
    plant.x0[1]: {uniform: [-0.3, 0.3]}
    plant.x0[2]: {uniform: [-0.3, 0.3]}
    plant.x0[3]: {uniform: [-0.3, 0.3]}
    plant.x0[4]: {uniform: [-0.3, 0.3]}
