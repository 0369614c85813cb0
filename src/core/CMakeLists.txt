# drqn::core — header-only pieces every module shares: the random engine, constants and the
# key tables of the configuration structs (core/keys.hpp, which needs yaml-cpp from its user).
add_library(drqn_core INTERFACE)
add_library(drqn::core ALIAS drqn_core)
set_target_properties(drqn_core PROPERTIES EXPORT_NAME core)
target_include_directories(drqn_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(drqn_core INTERFACE cxx_std_17)
install(TARGETS drqn_core EXPORT drqnTargets)
