# drqn::pointcloud: PCL-based. Compiled for baseline x86-64 like Debian's PCL (see DESIGN.md:
# -march=native or -mavx2 -mfma in code that includes PCL headers crashes inside PCL).
drqn_module(pointcloud
  SOURCES camera.cpp io.cpp knn_kernels.cpp outlier_removal.cpp pipeline.cpp radius_count.cpp reference.cpp voxel_grid.cpp
  PUBLIC_DEPS drqn_pcl_deps Eigen3::Eigen
  PRIVATE_DEPS drqn::core yaml-cpp Threads::Threads)
set_source_files_properties(knn_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi;-Wno-maybe-uninitialized")
