# A4D under a ramp disturbance d = 2t (unbounded).
include: common.yaml
disturbance:
  W: [[0, 1], [0, 0]]
  V: [[1, 0]]
  w0: [0, 2]
