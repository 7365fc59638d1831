# Live swap to a Python law: the built-in DOBC drives A4D from 0 to 10 s; at 10 s the Python DOBC, limited to
# ±20 deg, is started and, being stronger, takes over.
include: [a4d/dobc.yaml]
name: a4d-swap-to-python
description: built-in DOBC 0–10 s, then the Python DOBC with |u| <= 20 deg
controllers:
  dobc: {strength: 10}
  py:
    component: python:saturated_dobc.py
    observer: dob
    strength: 20
    launch: timeline
    params:
      K: [[2.3165, 9.9455, 4.0004, 13.8525]]
      u_max: 20
timeline:
  - {at: 10.0, start: py}
run:
  bumpless_time: 0.2
