# The paper's DOBC on A4D (Fig. 2's loop) under a gust the observer was not designed for: a Gauss–Markov gust from
# the user's source (examples/gust, `gust` on the component path) instead of the harmonic exosystem. The scenario's
# W, V, w0 stay the harmonic model the observer (13) uses. docs/sdk.md compares it with the robust law.
include: [a4d/dobc.yaml]
name: a4d-gust-dobc
description: DOBC (harmonic disturbance model) under a Gauss-Markov gust (user disturbance source)
disturbance:
  component: gust
  params: {sigma: 10, tau: 0.5, seed: 7}
