# One A4D run (docs/containers.md), one container per component, on a bridge network, Fast DDS over UDP only
# (participant profile dobcsim.network: multicast discovery, no shared memory):
#   SCENARIO=dobc CONTROLLER=dobc DOBCSIM_DOMAIN=7 OUT=$PWD/out/a4d-compose \
#     docker compose -f docker/compose.yml up --abort-on-container-exit --exit-code-from runner
#   docker compose -f docker/compose.yml down
# (docker-compose v1 takes the same arguments; with podman, point DOCKER_HOST at `podman system service`.)
# docker/a4d-compose.sh runs robust and DOBC this way and then draws the comparison.
#
# Variables:
#   SCENARIO        dobc | robust: scenarios/a4d/$SCENARIO.yaml (default dobc)
#   CONTROLLER      the controller of that scenario to run: dobc | robust (default dobc; must match SCENARIO)
#   OBSERVER        the observer to run (default dob)
#   DOBCSIM_DOMAIN  DDS domain id, 0..232 (default 0)
#   DOBCSIM_RUN_ID  the run id every component joins (default compose): concurrent runs need different ids (or domains)
#   OUT             host folder for the outputs (default ../out/a4d-compose, relative to this file); the run
#                   goes to $OUT/a4d-$SCENARIO (recording.csv, metrics.json, run.json, scenario.yaml, *.png)
#   START_TIMEOUT   seconds for every component to start and match (default 60)
#   RUNNER_ARGS     more dobcsim-run options, e.g. "--no-plots -q"
#   DOBCSIM_IMAGE   image (default localhost/dobcsim:runtime); DOBCSIM_NETWORK network name (default dobcsim-dds)
#   DOBCSIM_USER    uid:gid the runner writes $OUT as (default 0:0)
#
# The runner (dobcsim-run --external) decides the result: it waits for the four components, releases the
# lockstep, records and supervises them, and sends STOP. A component that ends keeps its container (entrypoint,
# DOBCSIM_HOLD_ON_EXIT=1) so that the runner, not compose, reports what happened; the runner's exit then stops
# the others and is the exit code of `up --exit-code-from runner`: 0 ok, 1 a component failed/died/stalled.

x-dobcsim: &dobcsim
  image: ${DOBCSIM_IMAGE:-localhost/dobcsim:runtime}
  build:
    context: ..
    dockerfile: docker/Dockerfile
    target: runtime
  networks: [dds]
  environment:
    DOBCSIM_HOLD_ON_EXIT: "1"
  stop_grace_period: 5s

services:
  plant:
    <<: *dobcsim
    command: >-
      plant --scenario /opt/dobcsim/share/dobcsim/scenarios/a4d/${SCENARIO:-dobc}.yaml
      --domain ${DOBCSIM_DOMAIN:-0} --run-id ${DOBCSIM_RUN_ID:-compose} --dds-profile dobcsim.network

  disturbance:
    <<: *dobcsim
    command: >-
      disturbance --scenario /opt/dobcsim/share/dobcsim/scenarios/a4d/${SCENARIO:-dobc}.yaml
      --domain ${DOBCSIM_DOMAIN:-0} --run-id ${DOBCSIM_RUN_ID:-compose} --dds-profile dobcsim.network

  observer:
    <<: *dobcsim
    command: >-
      observer --scenario /opt/dobcsim/share/dobcsim/scenarios/a4d/${SCENARIO:-dobc}.yaml --name ${OBSERVER:-dob}
      --domain ${DOBCSIM_DOMAIN:-0} --run-id ${DOBCSIM_RUN_ID:-compose} --dds-profile dobcsim.network

  controller:
    <<: *dobcsim
    command: >-
      controller --scenario /opt/dobcsim/share/dobcsim/scenarios/a4d/${SCENARIO:-dobc}.yaml --name ${CONTROLLER:-dobc}
      --domain ${DOBCSIM_DOMAIN:-0} --run-id ${DOBCSIM_RUN_ID:-compose} --dds-profile dobcsim.network

  runner:
    <<: *dobcsim
    environment:
      DOBCSIM_HOLD_ON_EXIT: "0"
    user: "${DOBCSIM_USER:-0:0}"
    volumes:
      - ${OUT:-../out/a4d-compose}:/out
    command: >-
      run /opt/dobcsim/share/dobcsim/scenarios/a4d/${SCENARIO:-dobc}.yaml --external
      --domain ${DOBCSIM_DOMAIN:-0} --run-id ${DOBCSIM_RUN_ID:-compose} --dds-profile dobcsim.network --out /out/a4d-${SCENARIO:-dobc}
      --start-timeout ${START_TIMEOUT:-60} ${RUNNER_ARGS:-}

networks:
  dds:
    name: ${DOBCSIM_NETWORK:-dobcsim-dds}
    driver: bridge
