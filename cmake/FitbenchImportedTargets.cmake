# Imported targets for the Debian libraries that ship no usable CMake targets:
# fitbench::kdl (orocos KDL + kdl_parser), fitbench::urdfdom and, with
# FITBENCH_IMPORT_BULLET, fitbench::bullet (double precision). Used by the build
# and by the installed package (fitbenchConfig.cmake), which needs the same
# names for the static libraries' link dependencies.
if(NOT TARGET fitbench::kdl)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(urdfdom_headers REQUIRED)
# orocos KDL 1.5 (variables only) and kdl_parser (a catkin package; its config
# drags in ROS cmake, so locate the library and header directly).
add_library(fitbench::kdl INTERFACE IMPORTED GLOBAL)
find_library(_kdl_lib NAMES orocos-kdl REQUIRED)
find_library(_kdl_parser_lib NAMES kdl_parser REQUIRED)
find_path(_kdl_parser_inc kdl_parser/kdl_parser.hpp REQUIRED)
find_library(_tinyxml_lib NAMES tinyxml REQUIRED)
find_library(_tinyxml2_lib NAMES tinyxml2 REQUIRED)
target_include_directories(fitbench::kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS} ${_kdl_parser_inc})
target_link_libraries(fitbench::kdl INTERFACE ${_kdl_parser_lib} ${_kdl_lib} ${_tinyxml_lib} ${_tinyxml2_lib}
                      Eigen3::Eigen)

add_library(fitbench::urdfdom INTERFACE IMPORTED GLOBAL)
target_include_directories(fitbench::urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS} ${urdfdom_headers_INCLUDE_DIRS})
target_link_libraries(fitbench::urdfdom INTERFACE ${urdfdom_LIBRARIES})
endif()

if(FITBENCH_IMPORT_BULLET AND NOT TARGET fitbench::bullet)
# Bullet's double-precision build. Its config file sets variables only (no
# targets), so wrap it in one imported target. The float64 libraries must be used
# together with BT_USE_DOUBLE_PRECISION, or btScalar's size disagrees at link time.
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake
             PATHS /usr/lib/x86_64-linux-gnu/cmake/bullet NO_DEFAULT_PATH)
if(NOT BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "Bullet's double-precision config was not found (need libbullet-dev's BulletConfig-float64.cmake)")
endif()
add_library(fitbench::bullet INTERFACE IMPORTED GLOBAL)
set(_bt_libs "")
foreach(_lib LinearMath Bullet3Common BulletCollision BulletDynamics)
  find_library(_bt_${_lib} NAMES ${_lib}-float64 REQUIRED)
  list(APPEND _bt_libs ${_bt_${_lib}})
endforeach()
target_include_directories(fitbench::bullet SYSTEM INTERFACE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_compile_definitions(fitbench::bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(fitbench::bullet INTERFACE ${_bt_libs})
endif()
