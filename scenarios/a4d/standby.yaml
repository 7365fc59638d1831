# Hot standby: DOBC drives the plant and the robust controller runs beside it with a lower strength. Kill the
# DOBC process at any time (for example `dobcsim-run scenarios/a4d/standby.yaml --fault kill:dobc@8000`, or
# `kill -9` from another terminal) and the plant fails over to the standby when DOBC's liveliness lease
# (200 ms) expires; no step is lost.
include: a4d.yaml
name: a4d-standby
description: DOBC active with a robust standby controller
controllers:
  dobc:
    law: dobc
    K: [[2.3165, 9.9455, 4.0004, 13.8525]]
    observer: dob
    strength: 20
  robust:
    law: robust
    epsilon: 0.1
    Q: {identity: 4}
    D: {transpose: [[0, 0, 50, 0]]}
    E: [[0, 1, 0, 0]]
    strength: 10
