# A4D under a constant disturbance d = 10.
include: common.yaml
disturbance:
  W: [[0]]
  V: [[10]]
  w0: [1]
