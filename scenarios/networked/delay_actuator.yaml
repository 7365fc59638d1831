# Networked-control study (docs/networked.md): a constant delay of 0..50 ms on the actuator link controller->plant.
name: delay-actuator
scenarios: [robust.yaml, dobc.yaml]
grid:
  network.links.controller->plant.delay: [0, 0.002, 0.004, 0.006, 0.008, 0.01, 0.0105, 0.011, 0.0115, 0.012, 0.016, 0.02, 0.03, 0.04, 0.05]
