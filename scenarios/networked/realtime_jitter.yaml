# The paper's DOBC on the A4D in real time (paced at 1 kHz over Fast DDS) with jittered links, held on the
# monotonic clock by each receiver (docs/networked.md, "In real time"): what a few ms of jitter and some loss do to
# DOBC on real processes. run.json's `network` has each link's delay and loss configured beside measured.
include: ../a4d/dobc.yaml
name: rt-jitter-dobc
description: A4D under DOBC in real time, jittered and lossy links
run:
  mode: realtime
network:
  seed: 3
  links:
    plant->observer: {delay: {uniform: [0, 0.002]}, loss: 0.05}
    controller->plant: {delay: {normal: {mean: 0.0015, std: 0.0005}}}
