# The A4D DOBC run on Kubernetes (docs/containers.md): one pod per component, discovery through a Fast DDS
# discovery server behind a Service (no multicast, as on most cluster networks), the outputs on a volume.
#   kubectl apply -f docker/kube/a4d.yaml      then      kubectl logs -f pod/dobcsim-runner
#   podman kube play --network NET docker/kube/a4d.yaml   (what the container CI runs: scripts/ci-containers.sh)
# Before use: the image (here localhost/dobcsim:runtime: push it to your registry and name it), the DDS domain
# (`--domain 0` in each pod) and the output volume (hostPath /tmp/dobcsim-kube below: a PersistentVolumeClaim
# on a real cluster). The runner (`--external`) decides the result: its pod's exit code.
apiVersion: v1
kind: Service
metadata:
  name: dobcsim-discovery
spec:
  selector: {app: dobcsim-discovery}
  ports: [{name: rtps, protocol: UDP, port: 11811, targetPort: 11811}]
---
apiVersion: v1
kind: Pod
metadata:
  name: dobcsim-discovery
  labels: {app: dobcsim-discovery}
spec:
  restartPolicy: Never
  containers:
    - name: server
      image: localhost/dobcsim:runtime
      workingDir: /tmp
      # UDP only (the profile file): nothing in /dev/shm
      args: [discovery-server, -i, "0", -l, 0.0.0.0, -p, "11811", -x, /opt/dobcsim/share/dobcsim/config/dds/discovery_server.xml]
---
apiVersion: v1
kind: Pod
metadata: {name: dobcsim-plant}
spec:
  restartPolicy: Never
  containers:
    - name: plant
      image: localhost/dobcsim:runtime
      workingDir: /tmp
      env: [{name: DOBCSIM_HOLD_ON_EXIT, value: "1"}]
      args: [plant, --scenario, /opt/dobcsim/share/dobcsim/scenarios/a4d/dobc.yaml, --domain, "0", --run-id, kube,
             --dds-profile, dobcsim.network, --discovery-server, "dobcsim-discovery:11811"]
---
apiVersion: v1
kind: Pod
metadata: {name: dobcsim-disturbance}
spec:
  restartPolicy: Never
  containers:
    - name: disturbance
      image: localhost/dobcsim:runtime
      workingDir: /tmp
      env: [{name: DOBCSIM_HOLD_ON_EXIT, value: "1"}]
      args: [disturbance, --scenario, /opt/dobcsim/share/dobcsim/scenarios/a4d/dobc.yaml, --domain, "0", --run-id, kube,
             --dds-profile, dobcsim.network, --discovery-server, "dobcsim-discovery:11811"]
---
apiVersion: v1
kind: Pod
metadata: {name: dobcsim-observer}
spec:
  restartPolicy: Never
  containers:
    - name: observer
      image: localhost/dobcsim:runtime
      workingDir: /tmp
      env: [{name: DOBCSIM_HOLD_ON_EXIT, value: "1"}]
      args: [observer, --scenario, /opt/dobcsim/share/dobcsim/scenarios/a4d/dobc.yaml, --name, dob, --domain, "0",
             --run-id, kube, --dds-profile, dobcsim.network, --discovery-server, "dobcsim-discovery:11811"]
---
apiVersion: v1
kind: Pod
metadata: {name: dobcsim-controller}
spec:
  restartPolicy: Never
  containers:
    - name: controller
      image: localhost/dobcsim:runtime
      workingDir: /tmp
      env: [{name: DOBCSIM_HOLD_ON_EXIT, value: "1"}]
      args: [controller, --scenario, /opt/dobcsim/share/dobcsim/scenarios/a4d/dobc.yaml, --name, dobc, --domain, "0",
             --run-id, kube, --dds-profile, dobcsim.network, --discovery-server, "dobcsim-discovery:11811"]
---
apiVersion: v1
kind: Pod
metadata: {name: dobcsim-runner}
spec:
  restartPolicy: Never
  containers:
    - name: runner
      image: localhost/dobcsim:runtime
      args: [run, /opt/dobcsim/share/dobcsim/scenarios/a4d/dobc.yaml, --external, --domain, "0", --run-id, kube,
             --dds-profile, dobcsim.network, --discovery-server, "dobcsim-discovery:11811", --out, /out/a4d-dobc,
             --start-timeout, "120", --no-plots, -q]
      volumeMounts: [{name: out, mountPath: /out}]
  volumes:
    - name: out
      hostPath: {path: /tmp/dobcsim-kube, type: DirectoryOrCreate}
