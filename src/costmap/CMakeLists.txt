# drqn::costmap: the rolling local costmap (OpenCV for images, the pointcloud module's types).
# Compiled for baseline x86-64 like the pointcloud module (it includes PCL headers).
drqn_module(costmap
  SOURCES config.cpp costmap.cpp frame_stack.cpp render.cpp
  PUBLIC_DEPS drqn::core drqn::pointcloud opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE_DEPS yaml-cpp)
