# swarmsearch as containers: one world and four agents, each its own container on a
# user-defined bridge network, UDP only (profiles/udp.xml: no shared memory between
# containers), results on a volume, logs on stdout/stderr.
#
#   docker compose -f docker/compose.yaml up            (podman: podman-compose -f ... up)
#
# Variables (environment or docker/.env):
#   SWARM_DOMAIN_ID   DDS domain id 0..232 (default 42)
#   SWARM_SCENARIO    scenario file name in the image's scenarios/ (default scenario1.yaml)
#   SWARM_SEED        seed (default 1)
#   SWARM_TEAM_SIZE   team size, at most 4 with these services (default 4); agents
#                     whose id is above it exit at once with code 2
#   SWARM_RUN         run folder name under /results (default scenario1-compose)
#   SWARM_RESULTS     volume name or host directory mounted at /results (default: the
#                     named volume "results"; a host directory must be writable by
#                     uid 1000, the image's user "swarm")
#   BASE_IMAGE        base of the image build (default debian:bookworm)
#   SWARM_IMAGE       image name (default swarmsearch:latest)
# More agents: add services agent5... like agent4 with their --id and set SWARM_TEAM_SIZE.
# See docs/DEPLOYMENT.md.

# Every service runs the same image; each can build it (the build cache makes the
# repeats instant), so `up` works without a prior `build`.
x-swarm: &swarm
  image: ${SWARM_IMAGE:-swarmsearch:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
    args:
      BASE_IMAGE: ${BASE_IMAGE:-debian:bookworm}
  environment:
    SWARM_DOMAIN_ID: ${SWARM_DOMAIN_ID:-42}
    SWARM_QOS_FILE: /opt/swarmsearch/share/swarmsearch/profiles/udp.xml
  networks:
    - swarm

services:
  world:
    <<: *swarm
    command:
      - swarm-world
      - /opt/swarmsearch/share/swarmsearch/scenarios/${SWARM_SCENARIO:-scenario1.yaml}
      - --seed=${SWARM_SEED:-1}
      - --set=team.size=${SWARM_TEAM_SIZE:-4}
      - --out=/results/${SWARM_RUN:-scenario1-compose}
      - --wait-timeout=120
    volumes:
      - ${SWARM_RESULTS:-results}:/results

  agent1:
    <<: *swarm
    command: [swarm-agent, --id=1, --wait-timeout=180]
  agent2:
    <<: *swarm
    command: [swarm-agent, --id=2, --wait-timeout=180]
  agent3:
    <<: *swarm
    command: [swarm-agent, --id=3, --wait-timeout=180]
  agent4:
    <<: *swarm
    command: [swarm-agent, --id=4, --wait-timeout=180]

networks:
  swarm:
    driver: bridge

volumes:
  results:
