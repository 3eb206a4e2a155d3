# A user's project: nothing but find_package(phm) and phm::phm, plus the examples as installed
# (share/phm/examples), built exactly as shipped.
cmake_minimum_required(VERSION 3.22)
project(phm_consumer LANGUAGES CXX)
find_package(phm 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE phm::phm)
foreach(example quickstart cwru_health_indicator)
  add_executable(${example} "${PHM_INSTALLED_EXAMPLES}/${example}.cpp")
  target_link_libraries(${example} PRIVATE phm::phm)
endforeach()
# The extension examples: user-defined wavelet, feature, indicator and dynamics component.
foreach(example user_extensions custom_component)
  add_executable(${example} "${PHM_INSTALLED_EXAMPLES}/extending/${example}.cpp")
  target_link_libraries(${example} PRIVATE phm::phm)
endforeach()
