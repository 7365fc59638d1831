# dobcsim images. Build from the repository root (the context), with Docker or podman:
#   docker build -f docker/Dockerfile --target runtime -t localhost/dobcsim:runtime .
#   podman build -f docker/Dockerfile --target runtime -t localhost/dobcsim:runtime .
#   podman build -f docker/Dockerfile --target test -t localhost/dobcsim:test .   # fails if a test fails
#     (--build-arg CTEST_LABELS='unit|integration': only those layers; CCACHE_DIR: below)
# Stages: build (dev packages, compile, install to /opt/dobcsim), test (the whole test suite), runtime (the
# default: runtime libraries, python3-matplotlib and /opt/dobcsim; entrypoint docker/entrypoint.sh).
# Only the files the C++ build reads are copied before compiling, so editing docs or docker/ rebuilds nothing.

FROM debian:bookworm AS build
ARG JOBS=""
# No Slurm daemons in an image: the sweep's Slurm test (sweep.slurm) runs natively (scripts/test.sh) and is skipped here.
ENV DOBCSIM_SKIP_SLURM=1
# The image's build runs no tests: scipy and node (the recordings' independent readers in the tests) are not needed.
ENV DOBCSIM_SKIP_TEST_READERS=1
# The same packages as a native build, from the same script (its apt layer stays cached until it changes).
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt ./
COPY cmake cmake
COPY idl idl
COPY config config
COPY scenarios scenarios
COPY scripts/dobcsim-plot scripts/dobcsim-plot
COPY common common
COPY services services
COPY tests tests
# CCACHE_DIR: a compiler cache mounted into the build (scripts/ci-containers.sh passes the host's, read and written:
# `podman build -v DIR:/ccache --build-arg CCACHE_DIR=/ccache`); empty, the default: no cache. The objects depend on
# neither path (base directory /src, working directory not hashed) and ccache hashes the locale, so the host's is
# passed (--build-arg LANG=...; empty: unset): the native build's objects serve here when the host's compiler and
# headers are the image's versions (a host behind the mirror's point release, e.g. its glibc, is not); the image's
# own objects of an earlier build serve always. Declared here, after the apt layer, so that they do not re-run it.
ARG CCACHE_DIR=""
ARG LANG
ARG LC_ALL
ARG LC_CTYPE
ARG LC_MESSAGES
# Everything that is installed but the SDK (install component sdk: headers, static libraries, CMake package); the
# tests are added in the test stage, in the same build folder, so only they are compiled there; RelWithDebInfo
# like scripts/build.sh, so the container's binaries compute the same bytes as a native build; installed stripped. runtime-packages.txt: the Debian packages of the libraries they load.
# A cold build, so the libraries in unity batches (DOBCSIM_UNITY_BUILD, top-level CMakeLists.txt: about a third
# less compile CPU, the same bytes).
RUN if [ -n "$CCACHE_DIR" ]; then launcher=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache; else launcher=; fi \
 && for v in LANG LC_ALL LC_CTYPE LC_MESSAGES; do eval "[ -n \"\${$v:-}\" ] || unset $v"; done \
 && export CCACHE_BASEDIR=/src CCACHE_NOHASHDIR=1 CCACHE_SLOPPINESS=pch_defines,time_macros \
 && cmake -S /src -B /src/build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_INSTALL_PREFIX=/opt/dobcsim \
      -DDOBCSIM_BUILD_TESTS=OFF -DDOBCSIM_BUILD_BENCH=OFF -DDOBCSIM_UNITY_BUILD=ON $launcher >/dev/null \
 && cmake --build /src/build -j "${JOBS:-$(nproc)}" \
 && cmake --install /src/build --strip --component Unspecified >/dev/null \
 && for f in /opt/dobcsim/bin/*; do ldd "$f" 2>/dev/null | awk '/=> \// { print $3 }'; done | sort -u >/tmp/libs \
 && : >/tmp/pkgs && while read -r lib; do \
      dpkg -S "$(readlink -f "$lib")" >>/tmp/pkgs 2>/dev/null || dpkg -S "$lib" >>/tmp/pkgs 2>/dev/null \
        || dpkg -S "${lib#/usr}" >>/tmp/pkgs 2>/dev/null || { echo "no Debian package has $lib" >&2; exit 1; }; \
    done </tmp/libs \
 && cut -d: -f1 /tmp/pkgs | sort -u >/opt/dobcsim/share/dobcsim/runtime-packages.txt && rm -f /tmp/libs /tmp/pkgs \
 && echo "runtime packages: $(tr '\n' ' ' </opt/dobcsim/share/dobcsim/runtime-packages.txt)"
# Install component extras, read by no build step, so copied after the compile: share/dobcsim/examples and
# bin/dobcsim-networked-study. (The test stage builds examples/ against the SDK the tests install: sdk.install.)
COPY examples examples
COPY scripts/networked-study.sh scripts/networked-study.sh
RUN cmake --install /src/build --component extras >/dev/null

FROM build AS test
ARG JOBS=""
ARG CCACHE_DIR=""
ARG LANG
ARG LC_ALL
ARG LC_CTYPE
ARG LC_MESSAGES
# CTEST_LABELS: a ctest label regex to run only those tests (by hand: CI builds the runtime stage only, the tests ran natively on the
# same code); empty, the default: the whole suite.
ARG CTEST_LABELS=""
# Unit, in-process and multi-process tests (Fast DDS on the build container's own loopback); a failing test
# fails the build. The load tests (Load.*: stress-ng on both cores, 2.5 min) are left to the native stage of
# .ci/run, which runs them on the same code: here they would only repeat it.
# The tests' independent readers of the recordings (scipy, node + npm), which the build stage skipped.
RUN DOBCSIM_SKIP_TEST_READERS=0 DOBCSIM_SKIP_SLURM=1 /src/scripts/install-deps.sh && apt-get clean && rm -rf /var/lib/apt/lists/*
# docs/scenarios.md holds the generated key reference a test compares with the declarations.
COPY docs docs
RUN for v in LANG LC_ALL LC_CTYPE LC_MESSAGES; do eval "[ -n \"\${$v:-}\" ] || unset $v"; done \
 && export CCACHE_BASEDIR=/src CCACHE_NOHASHDIR=1 CCACHE_SLOPPINESS=pch_defines,time_macros \
 && cmake -S /src -B /src/build -DDOBCSIM_BUILD_TESTS=ON >/dev/null \
 && cmake --build /src/build -j "${JOBS:-$(nproc)}" \
 && ctest --test-dir /src/build -j 2 --output-on-failure --timeout 900 -E '^Load[.]' ${CTEST_LABELS:+-L "$CTEST_LABELS"}

FROM debian:bookworm AS runtime
ENV PATH=/opt/dobcsim/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    MPLCONFIGDIR=/var/cache/dobcsim/matplotlib
# The runtime libraries known so far and what dobcsim-plot needs: one cached layer. python3-munkres satisfies
# python3-fonttools' "python3-scipy | python3-munkres", which otherwise brings scipy, pythran, g++ and boost (+500 MB).
# fastdds-tools: fast-discovery-server (entrypoint discovery-server; docker/kube); openssl: dobcsim-pki / --secure.
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libfoonathan-memory0.7.2 libtinyxml2-9 libssl3 libsqlite3-0 \
      libsundials-cvode6 libsundials-arkode5 libyaml-cpp0.7 libsdp0 liblapack3 libblas3 libgfortran5 \
      libzip4 libexpat1 libmatio11 libzstd1 liblz4-1 \
      python3 python3-matplotlib python3-munkres python3-numpy \
      fastdds-tools openssl \
 && apt-get clean && rm -rf /var/lib/apt/lists/* \
 && mkdir -p "$MPLCONFIGDIR" /out && python3 -c "import matplotlib.pyplot" && chmod -R a+rwX /var/cache/dobcsim
COPY --from=build /opt/dobcsim /opt/dobcsim
# Any library package the build stage found that the layer above lacks (none: no apt at all), then a check that
# every executable loads and answers --help.
RUN missing=$(for p in $(cat /opt/dobcsim/share/dobcsim/runtime-packages.txt); do \
                dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'ok installed' || echo "$p"; done) \
 && if [ -n "$missing" ]; then \
      echo "installing runtime packages not in the cached layer: $missing" \
      && apt-get update -qq \
      && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing \
      && apt-get clean && rm -rf /var/lib/apt/lists/*; \
    fi \
 && ! ldd /opt/dobcsim/bin/dobcsim-* 2>/dev/null | grep 'not found' \
 && for f in /opt/dobcsim/bin/dobcsim-*; do "$f" --help >/dev/null || { echo "$f --help failed" >&2; exit 1; }; done
COPY docker/entrypoint.sh /usr/local/bin/dobcsim-entrypoint
WORKDIR /out
# (/out is made above: `podman kube play` does not create a missing working directory, `podman run` does)
ENTRYPOINT ["/usr/local/bin/dobcsim-entrypoint"]
CMD ["help"]
