# External baselines of `articover bench` (docs/performance.md, "external" rows):
#  - OpenCV's distanceTransform (imgproc) beside Alg. 1;
#  - Embree ray casting beside Alg. 4.
# scripts/setup.sh installs both (libopencv-imgproc-dev, libembree-dev). A build without them
# still works: the bench then reports those rows "not installed". Only the bench code in
# experiments/ links them; sim/, gpu/ and planner/ never see them.
option(ARTICOVER_EXTERNAL_BASELINES "Measure OpenCV and Embree in articover bench when found" ON)

set(ARTICOVER_HAVE_OPENCV OFF)
set(ARTICOVER_HAVE_EMBREE OFF)
if(ARTICOVER_EXTERNAL_BASELINES)
  # Debian's libopencv-imgproc-dev ships no CMake config (that comes with the whole
  # libopencv-dev), so the headers and the two libraries are found directly.
  find_path(OPENCV_IMGPROC_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
  find_library(OPENCV_CORE_LIBRARY opencv_core)
  find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc)
  if(OPENCV_IMGPROC_INCLUDE_DIR AND OPENCV_CORE_LIBRARY AND OPENCV_IMGPROC_LIBRARY)
    add_library(articover_opencv INTERFACE)
    target_include_directories(articover_opencv SYSTEM INTERFACE ${OPENCV_IMGPROC_INCLUDE_DIR})
    target_link_libraries(articover_opencv INTERFACE ${OPENCV_IMGPROC_LIBRARY} ${OPENCV_CORE_LIBRARY})
    set(ARTICOVER_HAVE_OPENCV ON)
  endif()
  find_package(embree 3 QUIET)
  if(embree_FOUND)
    set(ARTICOVER_HAVE_EMBREE ON)
  endif()
endif()
message(STATUS "articover bench external baselines: OpenCV imgproc ${ARTICOVER_HAVE_OPENCV}, "
               "Embree ${ARTICOVER_HAVE_EMBREE}")
