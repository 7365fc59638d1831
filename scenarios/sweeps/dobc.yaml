# DOBC (paper Section 4 observer + u = −d̂ + Kx) on the uncertain A4D (uncertain_plant.yaml).
include: [../a4d/dobc.yaml, uncertain_plant.yaml]
