# End-to-end tests of the command-line drivers: each runs the real binary.
if(TARGET drqn-filter)
  drqn_test(test_tool_filter SOURCES test_filter.cpp DEPS drqn::pointcloud)
  target_compile_definitions(test_tool_filter PRIVATE DRQN_FILTER_EXE="$<TARGET_FILE:drqn-filter>")
  add_dependencies(test_tool_filter drqn-filter)
endif()
# drqn-sim record -> drqn-run: the replay reproduces the recorded actions.
if(TARGET drqn-run AND TARGET drqn-sim AND TARGET drqn_nav)
  drqn_test(test_tool_run SOURCES test_run.cpp DEPS drqn::nav opencv_videoio)
  target_compile_definitions(test_tool_run PRIVATE DRQN_RUN_EXE="$<TARGET_FILE:drqn-run>"
                                                   DRQN_SIM_EXE="$<TARGET_FILE:drqn-sim>")
  add_dependencies(test_tool_run drqn-run drqn-sim)
endif()
# Every tool refuses an output that is one of its inputs, before any work; numbers out of range
# are refused with the bound in words.
if(TARGET drqn-run AND TARGET drqn-sim AND TARGET drqn-costmap AND TARGET drqn-eval AND TARGET drqn-plot AND TARGET drqn-train)
  drqn_test(test_tool_inputs SOURCES test_inputs_kept.cpp test_cli_errors.cpp DEPS drqn::core)
  target_compile_definitions(test_tool_inputs PRIVATE
    DRQN_SIM_EXE="$<TARGET_FILE:drqn-sim>" DRQN_COSTMAP_EXE="$<TARGET_FILE:drqn-costmap>"
    DRQN_EVAL_EXE="$<TARGET_FILE:drqn-eval>" DRQN_PLOT_EXE="$<TARGET_FILE:drqn-plot>"
    DRQN_TRAIN_EXE="$<TARGET_FILE:drqn-train>" DRQN_RUN_EXE="$<TARGET_FILE:drqn-run>")
  add_dependencies(test_tool_inputs drqn-run drqn-sim drqn-costmap drqn-eval drqn-plot drqn-train)
endif()
# mpirun drqn-train / drqn-eval (label mpi; docs/scale-out.md): the learner and its actors, the
# sharded evaluation, a lost actor.
if(DRQN_HAVE_MPI AND MPIEXEC_EXECUTABLE AND TARGET drqn-train AND TARGET drqn-eval)
  drqn_test(test_tool_mpi SOURCES test_mpi.cpp DEPS drqn::nav LABELS mpi)
  target_compile_definitions(test_tool_mpi PRIVATE DRQN_TRAIN_EXE="$<TARGET_FILE:drqn-train>"
                                                   DRQN_EVAL_EXE="$<TARGET_FILE:drqn-eval>"
                                                   DRQN_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                                   DRQN_ABANDON_PROBE="$<TARGET_FILE:mpi_abandon_probe>")
  add_executable(mpi_abandon_probe mpi_abandon_probe.cpp)
  target_link_libraries(mpi_abandon_probe PRIVATE drqn::nav)
  drqn_warnings(mpi_abandon_probe)
  drqn_sanitize(mpi_abandon_probe)
  add_dependencies(test_tool_mpi drqn-train drqn-eval mpi_abandon_probe)
endif()
