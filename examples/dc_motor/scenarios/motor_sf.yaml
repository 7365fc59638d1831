# The baseline: the same K without the disturbance estimate, u = K x.
include: motor_dobc.yaml
name: motor-sf
description: DC motor under state feedback (the DOBC's K, no d̂)
controllers:
  dobc: null
  sf:
    law: state_feedback
    design: {alpha: 2}
