# A project that uses the installed drqn package, as a user's would.
cmake_minimum_required(VERSION 3.22)
project(drqn_consumer LANGUAGES CXX)
find_package(drqn REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE drqn::pointcloud)
# A robot's program: the Navigator through drqn::deploy (perception, control, rl; no Bullet).
add_executable(robot robot.cpp)
target_link_libraries(robot PRIVATE drqn::deploy)
