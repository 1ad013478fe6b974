# swarmsearch container image: swarm-world, swarm-agent and swarm-sim on Debian 12.
#
#   docker build -f docker/Dockerfile -t swarmsearch .            (from the checkout)
#   podman build --build-arg BASE_IMAGE=localhost/bookworm -f docker/Dockerfile -t swarmsearch .
#
# BASE_IMAGE: any Debian bookworm image (default debian:bookworm; without a registry,
# a local debootstrap image, see docs/DEPLOYMENT.md). BUILD_JOBS: parallel compile jobs
# (default: all cores). Two stages: the build stage has the -dev packages, cmake, ninja
# and fastddsgen; the runtime stage only the shared libraries, the binaries, the QoS
# and transport profiles and the scenarios, and runs as the unprivileged user "swarm".
ARG BASE_IMAGE=debian:bookworm

FROM ${BASE_IMAGE} AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      ca-certificates cmake ninja-build g++ \
      libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev libzstd-dev zlib1g-dev libcpp-httplib-dev \
      libprotobuf-dev protobuf-compiler \
      libfastrtps-dev libfastcdr-dev fastddsgen \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt ./
COPY cmake cmake
COPY idl idl
COPY common common
COPY agent agent
COPY world world
COPY view view
COPY launch launch
ARG BUILD_JOBS=
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
 && cmake --build /build -j "${BUILD_JOBS:-$(nproc)}"
# The layout the executables search: <prefix>/bin/swarm-*, and the QoS file in
# <prefix>/share/swarmsearch/ (docs/DDS.md).
RUN set -e; p=/opt/swarmsearch; mkdir -p $p/bin $p/share/swarmsearch; \
    install -m 0755 /build/world/swarm-world /build/agent/swarm-agent /build/world/swarm-sim /build/view/swarm-view $p/bin/; \
    strip $p/bin/*; \
    cp common/dds/swarm_qos.xml $p/share/swarmsearch/; \
    cp -r common/dds/profiles launch/scenarios $p/share/swarmsearch/
LABEL swarmsearch.stage=build

FROM ${BASE_IMAGE} AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libyaml-cpp0.7 libspdlog1.10 libfmt9 libzstd1 zlib1g libcpp-httplib0.11 libprotobuf32 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --create-home --uid 1000 --user-group --shell /usr/sbin/nologin swarm \
 && mkdir -p /results && chown swarm:swarm /results
COPY --from=build /opt/swarmsearch /opt/swarmsearch
ENV PATH=/opt/swarmsearch/bin:$PATH \
    SWARM_SCENARIOS=/opt/swarmsearch/share/swarmsearch/scenarios \
    SWARM_PROFILES=/opt/swarmsearch/share/swarmsearch/profiles
USER swarm
WORKDIR /results
LABEL swarmsearch.stage=runtime
# No entrypoint: the command is swarm-world, swarm-agent or swarm-sim (see compose.yaml).
CMD ["swarm-sim", "--help"]
