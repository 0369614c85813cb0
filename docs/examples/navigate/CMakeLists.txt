# A user's project: the installed drqn package through find_package, the whole library as drqn::drqn.
cmake_minimum_required(VERSION 3.22)
project(drqn_navigate_example LANGUAGES CXX)
find_package(drqn REQUIRED)
add_executable(navigate main.cpp)
target_link_libraries(navigate PRIVATE drqn::drqn)
