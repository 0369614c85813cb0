# Helpers shared by the module, tool, test and benchmark folders.

# Per-target warnings (never global flags); warnings become errors with DRQN_WERROR.
function(drqn_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(DRQN_WERROR)
    # GCC 12 reports false "may be used uninitialized" inside libstdc++ and its own intrinsics
    # headers (more so with sanitizers): kept as a warning, not an error.
    target_compile_options(${target} PRIVATE -Werror -Wno-error=maybe-uninitialized)
  endif()
endfunction()

# AddressSanitizer + UndefinedBehaviorSanitizer, applied per target when DRQN_SANITIZE is on.
function(drqn_sanitize target)
  if(DRQN_SANITIZE)
    # Under ASan, Eigen switches from malloc to its hand-made aligned allocator, which cannot free
    # what the (uninstrumented) PCL libraries allocate for the same Eigen-allocated point
    # vectors, and vice versa. Keep Eigen on plain malloc/free, as in every other build.
    target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
    # -O1 and line tables only (after the build type's flags, so they win): ASan's recommended
    # level, and under half the compile time of -O2 -g on most files; reports still name lines.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined -O1 -g1)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# drqn_module(<name> SOURCES <files...> [PUBLIC_DEPS <targets...>] [PRIVATE_DEPS <targets...>] [SHARED])
# Defines the library target drqn_<name>, its alias drqn::<name> and its install/export rules.
# Headers live in include/drqn/<name>/, sources in src/<name>/.
function(drqn_module name)
  cmake_parse_arguments(ARG "SHARED" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target drqn_${name})
  if(ARG_SHARED)
    add_library(${target} SHARED ${ARG_SOURCES})
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
  endif()
  add_library(drqn::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME drqn_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  drqn_warnings(${target})
  drqn_sanitize(${target})
  install(TARGETS ${target} EXPORT drqnTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# drqn_test(<name> SOURCES <files...> DEPS <targets...> [LABELS <labels...>])
# A GoogleTest executable whose cases ctest lists one by one.
function(drqn_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    DRQN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DRQN_BINARY_DIR="${PROJECT_BINARY_DIR}"
    DRQN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  drqn_warnings(${name})
  drqn_sanitize(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                       PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

# drqn_tool(<name> SOURCES <files...> DEPS <targets...>): a command-line driver in tools/.
function(drqn_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} CLI11::CLI11)
  drqn_warnings(${name})
  drqn_sanitize(${name})
  # installed drivers find the project's shared libraries beside them (prefix/lib)
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
