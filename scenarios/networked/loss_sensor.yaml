# Networked-control study (docs/networked.md): Bernoulli loss of 0..30 % on the sensor link (plant->observer for DOBC, plant->controller for the robust law), the last sample held;
# five realisations of the loss per value (network.seed).
name: loss-sensor
scenarios: [robust.yaml, dobc.yaml]
seed: 11
grid:
  network.links.plant->observer.loss: [0, 0.05, 0.1, 0.2, 0.3]
  network.links.plant->controller.loss: [0, 0.05, 0.1, 0.2, 0.3]
sample:
  count: 5
  keys:
    network.seed: {integers: [1, 1000000000]}
