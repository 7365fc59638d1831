# DOBC on the user's plant (examples/dc_motor, dc-motor on the component path) with Coulomb friction: the friction is
# not in the nominal model the observer and the gains were designed on, and enters like a disturbance on u.
include: motor_dobc.yaml
name: motor-dobc-friction
description: DC motor with Coulomb friction (user plant) under DOBC designed on the frictionless model
plant:
  component: dc-motor
  params: {J: 0.01, b: 0.1, K_t: 0.05, tau_c: 0.02}
