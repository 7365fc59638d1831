include: two_harmonics.yaml
name: two-harmonics-robust
description: A4D, two harmonics d = 25 cos 5t + 10 cos 12t, Petersen–Hollot robust state feedback
controllers:
  robust: {law: robust, epsilon: 0.1, Q: {identity: 4}, D: {transpose: [[0, 0, 50, 0]]}, E: [[0, 1, 0, 0]]}
