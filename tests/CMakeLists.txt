# One GoogleTest suite per module, each in its own folder; core's (header-only) always.
add_subdirectory(core)
foreach(module IN LISTS DRQN_MODULES)
  if(TARGET drqn_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt AND DRQN_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

# The installed package, used by a separate project through find_package(drqn).
add_test(NAME consumer_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(consumer_install PROPERTIES LABELS install TIMEOUT 600)

# The examples of docs/examples, built and run against the installed package (drqn::drqn).
add_test(NAME examples_install COMMAND bash ${PROJECT_SOURCE_DIR}/docs/examples/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(examples_install PROPERTIES LABELS install TIMEOUT 600)
