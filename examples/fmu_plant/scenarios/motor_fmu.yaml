# The DC motor of examples/dc_motor as the FMU motor.fmu (built beside this file by the example's CMakeLists.txt).
# The plant section's matrices are the nominal model the observer and the designs use; the plant that runs is the
# FMU, driven with u + d on its input u. The FMU's units (θ [rad], ω [rad/s]) reach the plots: no signals: here.
#   J = 0.01 kg m², b = 0.1 N m s, K_t = 0.05 N m/A:  θ̇ = ω,  ω̇ = −10 ω + 5 (u + d)
#   d = 2 cos(2π t) A-equivalent: a 1 Hz load torque of amplitude 0.1 N m
name: motor-fmu
description: DC motor (FMU, model exchange), 1 Hz load disturbance
time:
  step: 0.001
  duration: 10.0
plant:
  A0: [[0, 1], [0, -10]]
  B0: [[0], [5]]
  x0: [0.5, 0]                # the FMU's own start values are these (modelDescription.xml)
  integrator: {method: adams, rtol: 1.0e-10, atol: 1.0e-12}
  fmu:
    path: motor.fmu
    interface: model-exchange
    inputs: {u: u+d}
    state: [theta, omega]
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
