# A4D (paper Section 5) under the saturated DOBC: the paper's K and observer, the elevator limited to ±20 deg
# (the unlimited DOBC asks for up to 25.7 deg). Run it with the example built and on the component path:
#   dobcsim-run examples/saturated_dobc/scenarios/a4d_saturated.yaml --component-path build-sat --out out/sat
include: [a4d/dobc.yaml]   # scenarios/a4d/dobc.yaml, found on the include path wherever this file is (docs/scenarios.md)
name: a4d-saturated-dobc
description: A4D, DOBC with |u| <= 20 deg and anti-windup (examples/saturated_dobc)
controllers:
  dobc: null
  sat:
    component: saturated-dobc
    observer: dob
    params:
      K: [[2.3165, 9.9455, 4.0004, 13.8525]]
      u_max: 20
      tau: 0.05
