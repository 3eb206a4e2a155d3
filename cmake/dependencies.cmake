# Every dependency comes from the system (Debian packages); nothing is downloaded.
list(PREPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED CONFIG)   # Boost.Odeint is header-only: Boost::headers
find_package(nlohmann_json 3.10 REQUIRED)
find_package(FFTW3 REQUIRED)               # cmake/FindFFTW3.cmake (FFTW's own config is broken on Debian)
find_package(Threads REQUIRED)
