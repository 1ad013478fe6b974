# Sanitizer and fuzzing builds (docs/HARDENING.md).
#
#   -DSWARM_SANITIZE=address,undefined   ASan + UBSan on every target of the project
#   -DSWARM_SANITIZE=thread              TSan (the listener threads of the DDS shells)
#   -DSWARM_FUZZ=ON                      libFuzzer targets in tests/fuzz (clang only); the
#                                        whole project gets libFuzzer's coverage
#                                        instrumentation, ASan and UBSan
#
# Use a separate build tree per mode (build-asan/, build-tsan/, build-fuzz/): the flags
# apply to every target of the tree. UBSan does not recover (-fno-sanitize-recover), so a
# finding fails the test that triggers it; runtime options are in tests/sanitizers/.
set(SWARM_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread | empty (none)")
option(SWARM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(SWARM_SANITIZE AND SWARM_FUZZ)
  message(FATAL_ERROR "SWARM_FUZZ brings its own sanitizers (address,undefined); leave SWARM_SANITIZE empty")
endif()

set(_swarm_san "")
if(SWARM_SANITIZE)
  string(REPLACE "," ";" _swarm_list "${SWARM_SANITIZE}")
  foreach(s IN LISTS _swarm_list)
    if(NOT s MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR "SWARM_SANITIZE: '${s}' is not one of address, undefined, thread, leak")
    endif()
  endforeach()
  if("thread" IN_LIST _swarm_list AND ("address" IN_LIST _swarm_list OR "leak" IN_LIST _swarm_list))
    message(FATAL_ERROR "SWARM_SANITIZE: thread cannot be combined with address or leak")
  endif()
  set(_swarm_san "${SWARM_SANITIZE}")
elseif(SWARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARM_FUZZ needs clang (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++ -DSWARM_FUZZ=ON")
  endif()
  set(_swarm_san "address,undefined")
  # Coverage feedback for libFuzzer in every library the targets link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(_swarm_san)
  # -O1 -g: readable stacks at a bearable speed, whatever the build type.
  add_compile_options(-fsanitize=${_swarm_san} -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=${_swarm_san})
  if(_swarm_san MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_compile_definitions(SWARM_SANITIZED=1)
endif()
