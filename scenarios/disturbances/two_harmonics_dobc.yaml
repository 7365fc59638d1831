include: two_harmonics.yaml
name: two-harmonics-dobc
description: A4D, two harmonics d = 25 cos 5t + 10 cos 12t, DOBC with designed gains
controllers:
  dobc: {law: dobc, design: {alpha: 2.0}, observer: dob}
