# Petersen–Hollot robust state feedback on the uncertain A4D (uncertain_plant.yaml).
include: [../a4d/robust.yaml, uncertain_plant.yaml]
