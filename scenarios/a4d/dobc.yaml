# Fig. 2 of Guo & Chen (2002): DOBC u = −d̂ + K x with the Section 4 disturbance observer.
include: a4d.yaml
name: a4d-dobc
description: A4D under disturbance-observer-based control (paper Fig. 2)
controllers:
  dobc:
    law: dobc
    K: [[2.3165, 9.9455, 4.0004, 13.8525]]   # the paper's gain (LMI (16))
    observer: dob
