# The paper's DOBC on the A4D (Fig. 2) with its three links modelled: the sensor (plant->observer), the estimate
# (observer->controller) and the actuator (controller->plant). All perfect here; the study's sweeps vary them.
# docs/networked.md.
include: ../a4d/dobc.yaml
name: net-dobc
description: A4D under DOBC, links modelled (perfect unless a sweep varies them)
network:
  seed: 1
  links:
    plant->observer: {delay: 0, loss: 0}
    observer->controller: {delay: 0, loss: 0}
    controller->plant: {delay: 0, loss: 0}
