# drqn::nav: what connects the simulator and the learning core — driving policies, evaluation
# with the paper's metrics, the training loop. Baseline flags (it includes PCL through sim).

# The controller presets (data/controllers/*.yaml), built into the library.
file(GLOB drqn_presets CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/controllers/*.yaml)
list(SORT drqn_presets)
set(DRQN_PRESET_ENTRIES "")
foreach(preset IN LISTS drqn_presets)
  get_filename_component(preset_name ${preset} NAME_WE)
  file(READ ${preset} preset_text)
  string(APPEND DRQN_PRESET_ENTRIES "      {\"${preset_name}\", R\"drqnpreset(${preset_text})drqnpreset\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${preset})
endforeach()
configure_file(presets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/presets.cpp @ONLY)

drqn_module(nav
  SOURCES policy.cpp scan.cpp collision.cpp dwa.cpp waypoint.cpp waypoint_steering.cpp evaluate.cpp plot.cpp train_config.cpp train_config_load.cpp trainer.cpp trainer_eval.cpp trainer_checkpoint.cpp navigator.cpp recording.cpp shield.cpp recovery.cpp navigator_config.cpp
          controller.cpp ${CMAKE_CURRENT_BINARY_DIR}/presets.cpp
  PUBLIC_DEPS drqn::sim drqn::rl)
