# drqn::rl — the learning core (layers, networks, agents, replay, curriculum, model files).
# Eigen only: no PCL, OpenCV, Bullet or yaml-cpp here.
find_package(OpenMP REQUIRED)

drqn_module(rl SHARED
  SOURCES
    tensor.cpp
    layers.cpp
    network.cpp
    network_config.cpp
    optim.cpp
    serialize.cpp
    observation.cpp
    replay.cpp
    policy.cpp
    dqn_agent.cpp
    curriculum.cpp
    ppo_agent.cpp
  PUBLIC_DEPS Eigen3::Eigen drqn::core
  PRIVATE_DEPS OpenMP::OpenMP_CXX)

# ABI between this library and its consumers. The library is compiled for the host CPU (AVX-512:
# Eigen would then align its heap blocks and fixed-size members to 64 bytes), while consumers
# that also include PCL must stay baseline x86-64 (16-byte SSE alignment). Capping Eigen's
# alignment at 16 bytes on both sides — PUBLIC, so every consumer gets the same value — makes
# Eigen objects and their heap allocations layout-compatible across the boundary; AVX code then
# uses unaligned loads, which cost little on this hardware.
target_compile_definitions(drqn_rl PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
# Large enough that Eigen's sequential GEMM keeps its packing blocks on the stack for the
# batch-1 action path (no heap allocation per step). Private: no effect on the ABI.
target_compile_definitions(drqn_rl PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=1048576)
if(DRQN_NATIVE)
  # Eigen 3.4 sizes its heap blocks by the widest SIMD (64 bytes with AVX-512) whatever
  # EIGEN_MAX_ALIGN_BYTES says, and then uses an allocator that baseline code cannot free.
  # Use plain malloc/free like baseline consumers do (except under ASan, where Eigen's baseline
  # code also switches to its own allocator), with a library-local 64-byte aligned malloc
  # (aligned_malloc.cpp) for Eigen's packed GEMM blocks.
  target_sources(drqn_rl PRIVATE aligned_malloc.cpp)
  target_link_options(drqn_rl PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
  set_property(TARGET drqn_rl APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
  if(NOT DRQN_SANITIZE)
    target_compile_definitions(drqn_rl PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  target_compile_options(drqn_rl PRIVATE -march=native
    # GCC 12 reports false "may be used uninitialized" inside its own AVX-512 intrinsics
    -Wno-maybe-uninitialized)
  # Bind the library's own (AVX-512) Eigen instantiations locally instead of to a baseline copy
  # that an executable may export under the same name.
  target_link_options(drqn_rl PRIVATE -Wl,-Bsymbolic-functions)
endif()
