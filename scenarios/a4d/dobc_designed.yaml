# DOBC as in Fig. 2, but with gains synthesised from the paper's LMIs when the scenario is loaded, instead of the
# paper's numbers: K from (16) with decay rate α = 2 (gain bound minimised), L from (17) with α = 2. The
# certificates (margins, eigenvalues, solver status) are in the run's gains.yaml and scenario.yaml.
include: a4d.yaml
name: a4d-dobc-designed
description: A4D under DOBC with K and L designed from LMIs (16) and (17), decay rate 2 1/s each
observers:
  dob:
    L: null               # replace the paper's L of a4d.yaml by a design
    design: {alpha: 2.0}
controllers:
  dobc:
    law: dobc
    design: {alpha: 2.0}
    observer: dob
