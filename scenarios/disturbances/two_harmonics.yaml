# A4D under a two harmonics d = 25 cos 5t + 10 cos 12t.
include: common.yaml
disturbance:
  W: [[0, 5, 0, 0], [-5, 0, 0, 0], [0, 0, 0, 12], [0, 0, -12, 0]]
  V: [[25, 0, 10, 0]]
  w0: [1, 0, 1, 0]
