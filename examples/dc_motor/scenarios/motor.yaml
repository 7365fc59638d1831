# A second plant: a DC motor, 2 states, under a harmonic load torque of its own, with gains designed at load from
# the paper's LMIs (16) and (17). This file is the nominal linear model with model (1) as the plant; motor_dobc.yaml
# and friends add the controllers, motor_friction.yaml runs the user's plant with Coulomb friction.
#   J = 0.01 kg m², b = 0.1 N m s, K_t = 0.05 N m/A:  θ̇ = ω,  ω̇ = −10 ω + 5 (u + d)
#   d = 2 cos(2π t) A-equivalent: a 1 Hz load torque of amplitude 0.1 N m
name: motor
description: DC motor, 1 Hz load disturbance
time:
  step: 0.001
  duration: 10.0
plant:
  A0: [[0, 1], [0, -10]]
  B0: [[0], [5]]
  x0: [0.5, 0]
  integrator: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
disturbance:
  W: [[0, 2*pi], [-2*pi, 0]]
  V: [[2, 0]]
  w0: [1, 0]
observers:
  dob:
    kind: disturbance
    design: {alpha: 3}          # LMI (17): W + L B0 V with decay rate ≥ 3
metrics:
  window_start: 5.0
  estimate_window: 5.0
