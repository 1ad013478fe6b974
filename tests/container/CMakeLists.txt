# Container test (DESIGN.md sec. 7): podman builds docker/Dockerfile (base image made
# with debootstrap, cached) and podman-compose runs docker/compose.yaml; the results
# must equal swarm-sim's. Needs root; installs podman, podman-compose, runc and
# debootstrap with apt-get when missing; exits 77 (skipped, with the reason) when that
# cannot work. The first run builds the image (about 15 min with one compile job on two
# shared cores); later runs reuse podman's layer cache.
add_test(NAME container.compose
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:swarm-sim> 114
          ${CMAKE_CURRENT_BINARY_DIR}/compose)
set_tests_properties(container.compose PROPERTIES
  TIMEOUT 3600
  RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77
  LABELS "container")
