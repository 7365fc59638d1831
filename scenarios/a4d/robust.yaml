# Fig. 1 of Guo & Chen (2002): the Petersen–Hollot (1986) robust state feedback under the harmonic
# disturbance. The observer still runs, so d̂ is recorded, but the controller does not use it.
include: a4d.yaml
name: a4d-robust
description: A4D under Petersen–Hollot robust state feedback (paper Fig. 1)
controllers:
  robust:
    law: robust
    # A0ᵀP + PA0 − P(B0B0ᵀ/ε − DDᵀ)P + EᵀE + εQ = 0,  K_r = −B0ᵀP/(2ε); solvable here for 0 < ε < 0.3825
    epsilon: 0.1
    Q: {identity: 4}
    D: {transpose: [[0, 0, 50, 0]]}   # the uncertain (3,2) entry: D = 50 e3
    E: [[0, 1, 0, 0]]                 # E = e2ᵀ
