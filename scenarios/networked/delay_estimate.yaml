# Networked-control study (docs/networked.md): a constant delay of 0..50 ms on the estimate link observer->controller (DOBC only: the robust law runs once, as the reference).
name: delay-estimate
scenarios: [robust.yaml, dobc.yaml]
grid:
  network.links.observer->controller.delay: [0, 0.002, 0.004, 0.006, 0.008, 0.01, 0.0105, 0.011, 0.0115, 0.012, 0.016, 0.02, 0.03, 0.04, 0.05]
