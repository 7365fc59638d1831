#!/usr/bin/env bash
# Builds the local base image localhost/debian:bookworm for podman (what `FROM debian:bookworm` resolves to when
# no registry is reachable): debootstrap --variant=minbase from the host's apt mirror, then `podman import`.
# Does nothing if the image exists. Needs root and scripts/install-deps.sh --containers.
# Usage: docker/base-image.sh [IMAGE]    (default localhost/debian:bookworm)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=podman-lib.sh
source "$here/podman-lib.sh"
dobcsim_podman_configure
dobcsim_podman_base_image "${1:-localhost/debian:bookworm}"
