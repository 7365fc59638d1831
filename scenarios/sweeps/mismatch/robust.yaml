# The robust law under a true disturbance apart from the model (true_disturbance.yaml).
include: [../../a4d/robust.yaml, true_disturbance.yaml]
