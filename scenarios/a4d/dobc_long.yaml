# The DOBC run of Fig. 2 for 200 s instead of 20 (200,000 steps): a run long enough to act on while it goes
# (scripts/ci-containers.sh kills its controller's process mid-run; at ~4,000 steps/s that leaves ~50 s, however
# slow `podman exec` is on a loaded machine). The first 20 s are Fig. 2's.
include: dobc.yaml
name: a4d-dobc-long
description: A4D under DOBC for 200 s (for tests that act on a running loop)
time:
  duration: 200.0
