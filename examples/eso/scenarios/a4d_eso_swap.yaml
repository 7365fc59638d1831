# Live swap of the observer in the loop: the paper's DOBC uses the paper's observer (13) from 0 to 10 s. The ESO
# joins the run at 5 s (launch: timeline: the runner starts its process when the plant holds before that step, and
# it converges from there); at 10 s a DOBC that reads the ESO is started and, stronger, takes over; at 15 s the
# paper's observer and its DOBC leave (stopped). Its recording has the ESO's columns empty before 5 s and the
# paper observer's empty from 15 s.
include: [a4d/dobc.yaml]
name: a4d-swap-to-eso
description: DOBC with the paper's observer 0–10 s, then DOBC with the user's ESO (joined at 5 s)
observers:
  eso:
    component: linear-eso
    launch: timeline
    params: {omega0: 50}
controllers:
  dobc:
    strength: 10
  dobc_eso:
    law: dobc
    K: [[2.3165, 9.9455, 4.0004, 13.8525]]
    observer: eso
    strength: 20
    launch: timeline
timeline:
  - {at: 5.0, start: eso}
  - {at: 10.0, start: dobc_eso}
  - {at: 15.0, stop: dobc}
  - {at: 15.0, stop: dob}
