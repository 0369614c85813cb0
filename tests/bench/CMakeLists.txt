# Google Benchmark programs: bench_<module>.cpp, each measuring the project against its peer
# (PCL, plain loops, Eigen sgemm) in the same binary. Never run by ctest.
function(drqn_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE DRQN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  drqn_warnings(${name})
endfunction()

foreach(module IN LISTS DRQN_MODULES)
  if(TARGET drqn_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
  endif()
endforeach()
