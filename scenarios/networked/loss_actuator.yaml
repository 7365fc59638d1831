# Networked-control study (docs/networked.md): Bernoulli loss of 0..30 % on the actuator link controller->plant, the last sample held;
# five realisations of the loss per value (network.seed).
name: loss-actuator
scenarios: [robust.yaml, dobc.yaml]
seed: 11
grid:
  network.links.controller->plant.loss: [0, 0.05, 0.1, 0.2, 0.3]
sample:
  count: 5
  keys:
    network.seed: {integers: [1, 1000000000]}
