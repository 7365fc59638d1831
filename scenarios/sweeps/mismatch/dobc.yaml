# DOBC under a true disturbance apart from its observer's model (true_disturbance.yaml).
include: [../../a4d/dobc.yaml, true_disturbance.yaml]
