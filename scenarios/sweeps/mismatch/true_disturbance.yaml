# The exosystem that drives the plant, apart from the observers' model (disturbance.W, V): from the first step
# (t = h; over [0, h) the model's) the disturbance comes from this W and V, w carried on from w0. A sweep varies
# timeline[1].disturbance.W to vary the truth with the model fixed, or disturbance.W for the reverse.
timeline:
  - {at: 0.001, disturbance: {W: [[0, 5], [-5, 0]], V: [[25, 0]]}}
