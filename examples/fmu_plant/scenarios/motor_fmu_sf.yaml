# The baseline: the same K without the disturbance estimate, u = K x, on the FMU motor.
include: motor_fmu_dobc.yaml
name: motor-fmu-sf
description: DC motor (FMU) under state feedback (the DOBC's K, no d̂)
controllers:
  dobc: null
  sf:
    law: state_feedback
    design: {alpha: 2}
