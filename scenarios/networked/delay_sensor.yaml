# Networked-control study (docs/networked.md): a constant delay of 0..50 ms on the sensor link (plant->observer for DOBC, plant->controller for the robust law).
name: delay-sensor
scenarios: [robust.yaml, dobc.yaml]
grid:
  network.links.plant->observer.delay: [0, 0.002, 0.004, 0.006, 0.008, 0.01, 0.0105, 0.011, 0.0115, 0.012, 0.016, 0.02, 0.03, 0.04, 0.05]
  network.links.plant->controller.delay: [0, 0.002, 0.004, 0.006, 0.008, 0.01, 0.0105, 0.011, 0.0115, 0.012, 0.016, 0.02, 0.03, 0.04, 0.05]
