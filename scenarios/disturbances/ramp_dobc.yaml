include: ramp.yaml
name: ramp-dobc
description: A4D, ramp disturbance d = 2t (unbounded), DOBC with designed gains
controllers:
  dobc: {law: dobc, design: {alpha: 2.0}, observer: dob}
