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

services:
  world:
    environment:
      SWARM_SECURE_DIR: /keys
    volumes:
      - ${SWARM_KEYS:?set SWARM_KEYS to the absolute path of a swarm keys folder}:/keys:ro
  agent1: *secure
  agent2: *secure
  agent3: *secure
  agent4: *secure
