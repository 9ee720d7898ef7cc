# uavrelay container image: every command, QoS profiles and example missions, installed
# from the project's own Debian package (so the image is also a test of that package on
# a bare Debian 12). Build from the repository root:
#   podman build -f docker/Dockerfile -t uavrelay .                      # FROM debian:12
#   podman build -f docker/Dockerfile --build-arg BASE=localhost/debian:12 -t uavrelay .
# (the second with a base imported from mmdebstrap where there is no registry:
# scripts/test-containers makes one). To package a build tree you already have instead of
# building in the image, replace the build stage by a directory holding out/*.deb (CPack):
#   podman build -f docker/Dockerfile --build-context build=DIR -t uavrelay .
# (docker buildx build takes the same flag). Run one process per container (docker/compose.yaml)
# or a whole local mission: podman run --rm uavrelay   (uavrelay-launch, the paper mission).
ARG BASE=debian:12

# -- build: the project's bootstrap (build packages only) and release preset, then CPack.
FROM ${BASE} AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
COPY scripts/bootstrap scripts/bootstrap
RUN bash scripts/bootstrap --build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DUAVRELAY_BUILD_TESTS=OFF -DUAVRELAY_BUILD_BENCH=OFF \
 && cmake --build --preset release \
 && cd build/release && cpack -G DEB -B /out && rm -rf /out/_CPack_Packages

# -- runtime: the runtime package and what it depends on, nothing else; fastdds-tools for
# the discovery server service.
FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/uavrelay_*.deb /tmp/
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends /tmp/uavrelay_*.deb fastdds-tools \
 && rm -rf /var/lib/apt/lists/* /tmp/uavrelay_*.deb \
 && install -d -o uavrelay -g uavrelay /var/lib/uavrelay
COPY docker/entrypoint.sh /usr/local/bin/uavrelay-entrypoint
USER uavrelay
WORKDIR /var/lib/uavrelay
ENTRYPOINT ["/usr/local/bin/uavrelay-entrypoint"]
CMD ["uavrelay-launch"]
