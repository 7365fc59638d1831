# The paper's DOBC law (7) on A4D with its disturbance estimate from a user's observer: the linear ESO
# (examples/eso, built against the installed SDK) at bandwidth ω₀ = 50 rad/s, ten times the disturbance's 5 rad/s.
# The paper's observer (13) runs beside it, recorded but unused, for the comparison (docs/sdk.md has the table).
include: [a4d/dobc.yaml]
name: a4d-dobc-eso
description: DOBC with d̂ from a linear ESO (omega0 = 50 rad/s)
observers:
  eso:
    component: linear-eso
    params: {omega0: 50}
controllers:
  dobc:
    observer: eso
