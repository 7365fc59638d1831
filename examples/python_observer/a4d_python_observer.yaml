# The paper's DOBC on A4D (Fig. 2) with d̂ from the paper's observer (13) written in Python (dob.py). The built-in
# observer (13), `dob`, runs beside it on the same samples, recorded but unused: the two estimates agree to rounding.
include: [a4d/dobc.yaml]
name: a4d-python-observer
description: DOBC with the disturbance estimate from observer (13) in Python
observers:
  pydob:
    component: python:dob.py
    params:
      L: [[0, 0.1255,  0.0008, 0],
          [0, 0.6470, -0.0019, 0]]
controllers:
  dobc:
    observer: pydob
