set(the_description "Paracatadioptric camera calibration from line images (Geyer and Daniilidis)")

if(DEFINED OPENCV_INITIAL_PASS)
  # Inside OpenCV's build (OPENCV_EXTRA_MODULES_PATH): OpenCV adds Eigen's include path to
  # every module when it was configured WITH_EIGEN, which this module requires.
  if(NOT HAVE_EIGEN)
    ocv_module_disable(omnipara)
  endif()
  ocv_define_module(omnipara opencv_core opencv_imgproc WRAP python)
  return()
endif()

# Standalone: a plain shared library against the system's OpenCV and Eigen.
file(GLOB omnipara_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(opencv_omnipara SHARED ${omnipara_sources})
add_library(omnipara::omnipara ALIAS opencv_omnipara)
target_include_directories(opencv_omnipara PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/opencv4>)
target_link_libraries(opencv_omnipara PUBLIC opencv_core PRIVATE opencv_imgproc Eigen3::Eigen)
# CV_EXPORTS marks the symbols for export only when CVAPI_EXPORTS is defined.
target_compile_definitions(opencv_omnipara PRIVATE CVAPI_EXPORTS)
set_target_properties(opencv_omnipara PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                 VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(opencv_omnipara PRIVATE -Wall -Wextra)

install(TARGETS opencv_omnipara LIBRARY DESTINATION lib ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include/opencv4)
