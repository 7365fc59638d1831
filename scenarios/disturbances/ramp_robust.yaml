include: ramp.yaml
name: ramp-robust
description: A4D, ramp disturbance d = 2t (unbounded), Petersen–Hollot robust state feedback
controllers:
  robust: {law: robust, epsilon: 0.1, Q: {identity: 4}, D: {transpose: [[0, 0, 50, 0]]}, E: [[0, 1, 0, 0]]}
