# The robust law on the A4D (Fig. 1) with its two links modelled: the sensor (plant->controller) and the actuator
# (controller->plant). docs/networked.md.
include: ../a4d/robust.yaml
name: net-robust
description: A4D under the robust law, links modelled (perfect unless a sweep varies them)
network:
  seed: 1
  links:
    plant->controller: {delay: 0, loss: 0}
    controller->plant: {delay: 0, loss: 0}
