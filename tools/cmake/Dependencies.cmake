# Every third-party package, found once, exposed as an interface target ptg::dep::NAME so that
# each library links only what it needs. The Debian package names are in tools/setup.

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc video optflow calib3d)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(apriltag REQUIRED)
find_package(Threads REQUIRED)

find_program(PTG_FASTDDSGEN fastddsgen REQUIRED)
find_program(PTG_IDLC idlc REQUIRED)

function(ptg_interface_target name)
  add_library(ptg_dep_${name} INTERFACE)
  add_library(ptg::dep::${name} ALIAS ptg_dep_${name})
  target_link_libraries(ptg_dep_${name} INTERFACE ${ARGN})
endfunction()

ptg_interface_target(fastcdr fastcdr)
ptg_interface_target(fastdds fastrtps fastcdr)
ptg_interface_target(cyclonedds CycloneDDS::ddsc)
ptg_interface_target(eigen Eigen3::Eigen)
ptg_interface_target(opencv ${OpenCV_LIBS})
target_include_directories(ptg_dep_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
ptg_interface_target(yaml yaml-cpp)
ptg_interface_target(apriltag apriltag::apriltag apriltag::apriltag-utils)
ptg_interface_target(threads Threads::Threads)

# PCL is the slowest package to configure (it pulls VTK and Boost): found once, here, with only
# the modules ptgraph uses. Its headers stay inside a few .cpp files.
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters segmentation
                                          sample_consensus features people)
ptg_interface_target(pcl ${PCL_LIBRARIES})
target_include_directories(ptg_dep_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(ptg_dep_pcl INTERFACE ${PCL_DEFINITIONS})

# OpenNI2 (libopenni2-dev) has a pkg-config file and no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET libopenni2)
ptg_interface_target(openni2 PkgConfig::OPENNI2)

if(PTG_BUILD_TESTS)
  find_package(GTest REQUIRED)
  ptg_interface_target(gtest GTest::gtest GTest::gmock)
  ptg_interface_target(gtest_main GTest::gtest_main GTest::gmock)
endif()
if(PTG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  ptg_interface_target(benchmark benchmark::benchmark)
endif()
