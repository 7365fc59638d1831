# A4D plant, metrics and controllers shared by the disturbance scenarios. DOBC gains are designed for each
# disturbance model: K from LMI (16), L from LMI (17), both with decay rate 2 1/s.
include: ../a4d/a4d.yaml
observers:
  dob:
    L: null
    design: {alpha: 2.0}
