include: constant.yaml
name: constant-robust
description: A4D, constant disturbance d = 10, Petersen–Hollot robust state feedback
controllers:
  robust: {law: robust, epsilon: 0.1, Q: {identity: 4}, D: {transpose: [[0, 0, 50, 0]]}, E: [[0, 1, 0, 0]]}
