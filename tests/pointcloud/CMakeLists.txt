drqn_test(test_pointcloud
  SOURCES test_camera.cpp test_io.cpp test_voxel_grid.cpp test_outlier_removal.cpp test_pipeline.cpp test_radius_count.cpp
  DEPS drqn::pointcloud yaml-cpp)
