# Podman on Debian 12 as root, the way that works on this project's machines (docs/containers.md):
# runc, explicit ulimits, cgroupfs, a local debian:bookworm base image made with debootstrap (no registry),
# and docker-compose v1 talking to `podman system service` on a unix socket.
# Source this file; it defines functions only. Used by docker/base-image.sh, docker/a4d-compose.sh --podman and
# scripts/ci-containers.sh.

# Writes a containers.conf (runc, cgroupfs, file events, ulimits that root may set here) and exports
# CONTAINERS_CONF, unless CONTAINERS_CONF already names a file.
dobcsim_podman_configure() {
  if [[ -n ${CONTAINERS_CONF:-} && -f ${CONTAINERS_CONF} ]]; then
    return 0
  fi
  local dir=${DOBCSIM_PODMAN_DIR:-/tmp/dobcsim-podman-$(id -u)}
  mkdir -p "$dir"
  local nofile
  nofile=$(ulimit -Hn)
  [[ $nofile == unlimited ]] && nofile=1048576
  cat >"$dir/containers.conf" <<EOF
# Written by dobcsim's docker/podman-lib.sh.
[containers]
default_ulimits = ["nofile=$nofile:$nofile", "nproc=32768:32768"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
EOF
  export CONTAINERS_CONF=$dir/containers.conf
}

# The apt sources of this host that a plain Debian rootfs can use (Debian URIs, keyrings that Debian ships).
# Prints file names.
_dobcsim_debian_sources() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [[ -f $f ]] || continue
    grep -Eq '^[^#]*(https?://[^ ]*debian|deb\.debian\.org)' "$f" || continue
    # Every keyring it names must be one of Debian's.
    if grep -Eio 'signed-by[:=] *[^] ]+' "$f" | sed -E 's/^signed-by[:=] *//I' | grep -vq '/usr/share/keyrings/debian-archive'; then
      continue
    fi
    echo "$f"
  done
}

# The mirror the host's apt uses for bookworm (not the security archive); http://deb.debian.org/debian if none.
dobcsim_host_mirror() {
  local f mirror=""
  for f in $(_dobcsim_debian_sources); do
    mirror=$(awk '
      function emit(u) { if (!done) { print u; done = 1 } }
      function stanza() { if (uris != "" && suites ~ / bookworm / && uris !~ /security/) emit(uris); uris = ""; suites = "" }
      /^[[:space:]]*#/ { next }
      # one-line format: deb [options] URI suite components
      $1 == "deb" {
        i = 2; if ($i ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
        if ($(i + 1) == "bookworm" && $i !~ /security/) emit($i)
        next
      }
      # deb822 format
      tolower($1) == "uris:"   { uris = $2 }
      tolower($1) == "suites:" { suites = " " $0 " " }
      /^[[:space:]]*$/ { stanza() }
      END { stanza() }
    ' "$f")
    [[ -n $mirror ]] && break
  done
  echo "${mirror:-http://deb.debian.org/debian}"
}

# Builds localhost/debian:bookworm (what `FROM debian:bookworm` resolves to) with debootstrap from the host's
# mirror, unless podman already has it. It stays in podman's storage, so this runs once per machine.
dobcsim_podman_base_image() {
  local image=${1:-localhost/debian:bookworm}
  if podman image exists "$image"; then
    echo "base image: $image is present ($(podman image inspect --format '{{.Created}}' "$image"))"
    return 0
  fi
  command -v debootstrap >/dev/null || { echo "base image: debootstrap is missing (scripts/install-deps.sh --containers)" >&2; return 1; }
  local mirror rootfs f
  mirror=$(dobcsim_host_mirror)
  rootfs=$(mktemp -d /var/tmp/dobcsim-rootfs.XXXXXX)
  echo "base image: debootstrap --variant=minbase bookworm from $mirror"
  if ! debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$rootfs.log" 2>&1; then
    tail -n 30 "$rootfs.log" >&2
    rm -rf "$rootfs" "$rootfs.log"
    return 1
  fi
  rm -f "$rootfs.log"
  # The host's Debian sources (so bookworm-updates and -security come along), and its apt proxy if any.
  local copied=0
  for f in $(_dobcsim_debian_sources); do
    mkdir -p "$rootfs/etc/apt/sources.list.d"
    cp "$f" "$rootfs${f}"
    copied=1
  done
  if ((copied)) && ! _dobcsim_debian_sources | grep -qx /etc/apt/sources.list; then
    rm -f "$rootfs/etc/apt/sources.list"   # debootstrap's one-line file would duplicate the copied ones
  fi
  local proxy
  proxy=$(apt-config dump 2>/dev/null | grep -Ei '^Acquire::(http|https)::Proxy ' || true)
  [[ -n $proxy ]] && echo "$proxy" >"$rootfs/etc/apt/apt.conf.d/01proxy"
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin "$rootfs"/var/cache/apt/archives/*.deb
  tar -C "$rootfs" --numeric-owner -c . |
    podman import -q --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
      --change 'CMD ["/bin/bash"]' - "$image" >/dev/null
  local rc=$?
  rm -rf "$rootfs"
  ((rc == 0)) && echo "base image: imported $image"
  return $rc
}

# Starts `podman system service` on a unix socket (argument; default /run/dobcsim-podman-$$.sock), waits until it
# answers, and exports DOCKER_HOST for docker-compose / the docker client. Its pid is in DOBCSIM_PODMAN_SERVICE_PID.
dobcsim_podman_service_start() {
  local sock=${1:-/run/dobcsim-podman-$$.sock}
  local log=${DOBCSIM_PODMAN_SERVICE_LOG:-/dev/null}
  rm -f "$sock"
  podman system service --time=0 "unix://$sock" >"$log" 2>&1 &
  DOBCSIM_PODMAN_SERVICE_PID=$!
  DOBCSIM_PODMAN_SOCKET=$sock
  export DOCKER_HOST=unix://$sock
  local i
  for i in $(seq 1 100); do
    if [[ -S $sock ]] && podman --url "unix://$sock" version >/dev/null 2>&1; then
      return 0
    fi
    kill -0 "$DOBCSIM_PODMAN_SERVICE_PID" 2>/dev/null || break
    sleep 0.2
  done
  echo "podman system service did not come up on $sock" >&2
  dobcsim_podman_service_stop
  return 1
}

# Stops the service that dobcsim_podman_service_start started (by its pid) and removes its socket.
dobcsim_podman_service_stop() {
  if [[ -n ${DOBCSIM_PODMAN_SERVICE_PID:-} ]]; then
    kill -TERM "$DOBCSIM_PODMAN_SERVICE_PID" 2>/dev/null || true
    local i
    for i in $(seq 1 50); do
      kill -0 "$DOBCSIM_PODMAN_SERVICE_PID" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL "$DOBCSIM_PODMAN_SERVICE_PID" 2>/dev/null || true
    wait "$DOBCSIM_PODMAN_SERVICE_PID" 2>/dev/null || true
    DOBCSIM_PODMAN_SERVICE_PID=
  fi
  [[ -n ${DOBCSIM_PODMAN_SOCKET:-} ]] && rm -f "$DOBCSIM_PODMAN_SOCKET"
  return 0
}
