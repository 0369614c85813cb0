# The navigation stack, by role, in three libraries (baseline flags: they include PCL headers):
#   drqn::control  control/  the policies and what sits between the network and the wheels
#                            (DWA, the grid planner, the passage tracker, recovery, the start
#                            scan, the shield) and the one function that builds the stack
#   drqn::deploy   deploy/   drqn::Navigator for a real robot and its recordings
#   drqn::nav      train/    the training loop, its configuration and checkpoints
#                  eval/     evaluation with the paper's metrics, collision diagnosis, plots
#                  distributed/  MPI ranks and messages: actors, sharded evaluation
# control and deploy depend on drqn::perception and drqn::rl only: a robot links no Bullet.

# The controller presets (data/controllers/*.yaml), built into drqn::control.
file(GLOB drqn_presets CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/controllers/*.yaml)
list(SORT drqn_presets)
set(DRQN_PRESET_ENTRIES "")
foreach(preset IN LISTS drqn_presets)
  get_filename_component(preset_name ${preset} NAME_WE)
  file(READ ${preset} preset_text)
  string(APPEND DRQN_PRESET_ENTRIES "      {\"${preset_name}\", R\"drqnpreset(${preset_text})drqnpreset\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${preset})
endforeach()
configure_file(control/presets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/presets.cpp @ONLY)

drqn_module(control
  SOURCES control/policy.cpp control/scan.cpp control/dwa.cpp control/waypoint.cpp control/waypoint_steering.cpp
          control/shield.cpp control/recovery.cpp control/controller.cpp ${CMAKE_CURRENT_BINARY_DIR}/presets.cpp
  PUBLIC_DEPS drqn::perception drqn::rl
  PRIVATE_DEPS yaml-cpp)

drqn_module(deploy
  SOURCES deploy/navigator.cpp deploy/navigator_config.cpp deploy/recording.cpp
  PUBLIC_DEPS drqn::control
  PRIVATE_DEPS yaml-cpp)

drqn_module(nav
  SOURCES eval/evaluate.cpp eval/collision.cpp eval/perception_report.cpp eval/plot.cpp train/train_config.cpp train/train_config_load.cpp
          train/trainer.cpp train/trainer_eval.cpp train/trainer_checkpoint.cpp train/trainer_mpi.cpp train/oracle.cpp
          distributed/comm.cpp distributed/sharded_eval.cpp
  PUBLIC_DEPS drqn::control drqn::deploy drqn::sim drqn::rl)
# distributed/: MPI when DRQN_MPI finds it (docs/scale-out.md); one process otherwise.
if(DRQN_HAVE_MPI)
  target_compile_definitions(drqn_nav PRIVATE DRQN_HAVE_MPI)
  target_link_libraries(drqn_nav PRIVATE MPI::MPI_C)
endif()
