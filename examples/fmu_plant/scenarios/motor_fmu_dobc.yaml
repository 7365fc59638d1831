# The FMU motor under DOBC (7): u = −d̂ + K x, K from LMI (16), d̂ from the observer of motor_fmu.yaml.
include: motor_fmu.yaml
name: motor-fmu-dobc
description: DC motor (FMU) under DOBC
controllers:
  dobc:
    law: dobc
    design: {alpha: 2}          # LMI (16): A0 + B0 K with decay rate ≥ 2
    observer: dob
