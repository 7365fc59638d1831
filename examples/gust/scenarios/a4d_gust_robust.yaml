# The Petersen–Hollot robust law on A4D (Fig. 1's loop) under the same gust as a4d_gust_dobc.yaml (same seed: the
# same disturbance sample path, since the source depends on no input).
include: [a4d/robust.yaml]
name: a4d-gust-robust
description: robust state feedback under a Gauss-Markov gust (user disturbance source)
disturbance:
  component: gust
  params: {sigma: 10, tau: 0.5, seed: 7}
