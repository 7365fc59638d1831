include: constant.yaml
name: constant-dobc
description: A4D, constant disturbance d = 10, DOBC with designed gains
controllers:
  dobc: {law: dobc, design: {alpha: 2.0}, observer: dob}
