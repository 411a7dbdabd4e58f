# Every dependency comes from Debian 12 packages. Each is exposed as an imported
# target whose include directories are SYSTEM, so -Wall -Wextra stays quiet about
# third-party headers.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(urdfdom_headers REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

# Bullet, KDL and urdfdom as imported targets (shared with the installed package).
set(FITBENCH_IMPORT_BULLET ON)
include(${CMAKE_CURRENT_LIST_DIR}/FitbenchImportedTargets.cmake)
