# A user's project: nothing but find_package(phm) and phm::phm.
cmake_minimum_required(VERSION 3.22)
project(phm_consumer LANGUAGES CXX)
find_package(phm 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE phm::phm)
