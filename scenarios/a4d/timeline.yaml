# Live swap and failover on A4D (issue "Live component swap"): the robust controller drives the plant from 0 to
# 10 s; at 10 s the DOBC controller is started and, being stronger, takes over at that step; at 15 s the active
# DOBC process is killed (SIGKILL) and the robust controller, still running as a standby, takes over. Each switch
# is blended out over run.bumpless_time (0.2 s). The observer runs throughout, so d̂ has converged when DOBC joins.
# The switches are at steps 10000 and 15000 on every run (the runner holds the plant at those boundaries).
include: a4d.yaml
name: a4d-timeline
description: robust 0–10 s, DOBC joins at 10 s, DOBC killed at 15 s, robust standby takes over
controllers:
  robust:
    law: robust
    epsilon: 0.1
    Q: {identity: 4}
    D: {transpose: [[0, 0, 50, 0]]}
    E: [[0, 1, 0, 0]]
    strength: 10
  dobc:
    law: dobc
    K: [[2.3165, 9.9455, 4.0004, 13.8525]]
    observer: dob
    strength: 20
    launch: timeline
timeline:
  - {at: 10.0, start: dobc}
  - {at: 15.0, kill: dobc}
run:
  bumpless_time: 0.2
