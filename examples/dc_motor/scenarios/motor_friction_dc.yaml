# As motor_friction.yaml, with a constant mode added to the exosystem the observer assumes (w1' = 0, d = w1 + 2 w2):
# the true load has no constant part (w1(0) = 0), but the friction the plant adds does, and the observer now
# estimates it.
include: motor_friction.yaml
name: motor-dobc-friction-dc
description: DC motor with Coulomb friction, DOBC whose exosystem has a constant mode
disturbance:
  W: [[0, 0, 0], [0, 0, 2*pi], [0, -2*pi, 0]]
  V: [[1, 2, 0]]
  w0: [0, 1, 0]
