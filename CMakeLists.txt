cmake_minimum_required(VERSION 3.22)

# The version lives here and only here; drqn/version.hpp and the package config take it from this.
project(drqn VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "3D obstacle avoidance for mobile robots with a narrow depth camera (DRQN)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRQN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DRQN_BUILD_BENCH "Build the Google Benchmark programs under tests/bench" ON)
option(DRQN_BUILD_TOOLS "Build the command-line drivers" ON)
option(DRQN_NATIVE "Compile the Eigen-only rl module for the host CPU (-march=native)" ON)
option(DRQN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRQN_WERROR "Treat warnings as errors" OFF)
set(DRQN_MPI AUTO CACHE STRING "Scale out on MPI (drqn-train actors, sharded drqn-eval): AUTO when MPI is found, ON (required), OFF")
set_property(CACHE DRQN_MPI PROPERTY STRINGS AUTO ON OFF)
set(DRQN_ROS AUTO CACHE STRING "Build the ROS 1 node (ros/): AUTO when roscpp is found, ON (required), OFF")
set_property(CACHE DRQN_ROS PROPERTY STRINGS AUTO ON OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/drqnHelpers.cmake)

# ---- dependencies (Debian 12 packages) -------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# PCL's config pulls in VTK, whose targets name MPI::MPI_C: MPI must be found first.
find_package(MPI QUIET COMPONENTS C)
if(NOT DRQN_MPI MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "DRQN_MPI must be AUTO, ON or OFF, got '${DRQN_MPI}'")
endif()
if(DRQN_MPI STREQUAL "ON" AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "DRQN_MPI=ON: MPI not found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
endif()
set(DRQN_HAVE_MPI OFF)
if(MPI_C_FOUND AND NOT DRQN_MPI STREQUAL "OFF")
  set(DRQN_HAVE_MPI ON)
endif()
message(STATUS "drqn: MPI scale-out ${DRQN_HAVE_MPI}")
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters kdtree search)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET GLOBAL bullet)
find_package(Threads REQUIRED)
if(DRQN_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
endif()

# PCL's imported variables carry definitions and include paths; wrap them in one target.
add_library(drqn_pcl_deps INTERFACE)
target_include_directories(drqn_pcl_deps SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(drqn_pcl_deps INTERFACE ${PCL_LIBRARIES})
install(TARGETS drqn_pcl_deps EXPORT drqnTargets)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/drqn/version.hpp @ONLY)

# ---- modules: one target each, one folder each ------------------------------------------------
add_subdirectory(src/core)  # header-only, needed by every module
set(DRQN_MODULES pointcloud costmap rl perception sim nav)
set(DRQN_ENABLE_MODULES "${DRQN_MODULES}" CACHE STRING
    "Modules to build (a subset speeds up work on one module; dependants need their deps)")
foreach(module IN LISTS DRQN_ENABLE_MODULES)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

# drqn::drqn: the whole library in one name (every module built), for find_package(drqn) users.
add_library(drqn INTERFACE)
add_library(drqn::drqn ALIAS drqn)
foreach(module IN LISTS DRQN_MODULES)
  if(TARGET drqn_${module})
    target_link_libraries(drqn INTERFACE drqn_${module})
  endif()
endforeach()
install(TARGETS drqn EXPORT drqnTargets)

if(DRQN_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(DRQN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(DRQN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

# The ROS 1 node drqn_ros_node and its tests (label ros), when roscpp and the messages are found.
if(NOT DRQN_ROS MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "DRQN_ROS must be AUTO, ON or OFF, got '${DRQN_ROS}'")
endif()
if(NOT DRQN_ROS STREQUAL "OFF")
  add_subdirectory(ros)
endif()

# ---- install and package export ---------------------------------------------------------------
install(DIRECTORY include/drqn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/drqn/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/drqn)
install(EXPORT drqnTargets NAMESPACE drqn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drqn)
configure_package_config_file(cmake/drqnConfig.cmake.in
  ${PROJECT_BINARY_DIR}/drqnConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drqn)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/drqnConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/drqnConfig.cmake ${PROJECT_BINARY_DIR}/drqnConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drqn)
install(DIRECTORY data/configs data/controllers data/scenarios data/models
        DESTINATION ${CMAKE_INSTALL_DATADIR}/drqn OPTIONAL)
