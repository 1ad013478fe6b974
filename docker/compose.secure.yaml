# DDS Security for docker/compose.yaml: every container gets the credentials folder made
# by `swarm keys` read-only at /keys, and $SWARM_SECURE_DIR=/keys makes swarm-world and
# swarm-agent use their own credentials in it (world: /keys/world, agent i: /keys/agent-<i>).
#
#   launch/swarm keys /abs/keys --agents 4 && chown -R 1000 /abs/keys   # the image's user reads them
#   SWARM_KEYS=/abs/keys docker compose -f docker/compose.yaml -f docker/compose.secure.yaml up
#
# A container that cannot read or validate its files exits 2 naming the file
# (docs/DEPLOYMENT.md "DDS Security"). Ship each host only its own folder plus the
# public CA certificates and governance, never DIR/ca.
x-secure: &secure
  environment:
    SWARM_SECURE_DIR: /keys
  volumes:
    - ${SWARM_KEYS:?set SWARM_KEYS to the absolute path of a swarm keys folder}:/keys:ro
  # An agent whose authentication with the world never completes (Fast DDS 2.9) sees no
  # mission: it gives up after 30 s and the container is started again (a new participant
  # authenticates afresh), at most 3 times. run_mission.sh --secure does the same.
  restart: on-failure:3

services:
  world:
    environment:
      SWARM_SECURE_DIR: /keys
    volumes:
      - ${SWARM_KEYS:?set SWARM_KEYS to the absolute path of a swarm keys folder}:/keys:ro
  agent1:
    <<: *secure
    command: [swarm-agent, --id=1, --wait-timeout=30]
  agent2:
    <<: *secure
    command: [swarm-agent, --id=2, --wait-timeout=30]
  agent3:
    <<: *secure
    command: [swarm-agent, --id=3, --wait-timeout=30]
  agent4:
    <<: *secure
    command: [swarm-agent, --id=4, --wait-timeout=30]
