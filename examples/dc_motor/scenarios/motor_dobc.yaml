# The motor under DOBC (7): u = −d̂ + K x, K from LMI (16), d̂ from the observer of motor.yaml.
include: motor.yaml
name: motor-dobc
description: DC motor under DOBC
controllers:
  dobc:
    law: dobc
    design: {alpha: 2}          # LMI (16): A0 + B0 K with decay rate ≥ 2
    observer: dob
