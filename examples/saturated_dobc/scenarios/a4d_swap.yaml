# Live swap to a user's controller: the paper's DOBC drives A4D from 0 to 10 s; at 10 s the saturated DOBC (a
# separate executable built against the installed SDK) is started and, being stronger, takes over at that step.
include: [a4d/dobc.yaml]
name: a4d-swap-to-saturated
description: DOBC 0–10 s, then the user's saturated DOBC (|u| <= 20 deg)
controllers:
  dobc:
    strength: 10
  sat:
    component: saturated-dobc
    observer: dob
    strength: 20
    launch: timeline
    params:
      K: [[2.3165, 9.9455, 4.0004, 13.8525]]
      u_max: 20
timeline:
  - {at: 10.0, start: sat}
run:
  bumpless_time: 0.2
