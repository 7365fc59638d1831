# A4D (paper Section 5) with the DOBC written in Python (saturated_dobc.py, no limit here): the same loop as the
# built-in DOBC up to rounding. dobcsim-run examples/python_law/a4d_python.yaml --out out/python
include: [a4d/dobc.yaml]
name: a4d-python-dobc
description: A4D, the paper's DOBC as a Python law (examples/python_law)
controllers:
  dobc: null
  py:
    component: python:saturated_dobc.py
    observer: dob
    params:
      K: [[2.3165, 9.9455, 4.0004, 13.8525]]
