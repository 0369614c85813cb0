# Command-line drivers, one .cpp each; each is built once the modules it needs exist.
# Drivers of one module list themselves in tools/<module>.cmake.
foreach(module IN LISTS DRQN_MODULES)
  if(TARGET drqn_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
  endif()
endforeach()
