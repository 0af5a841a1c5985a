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

set_target_properties(opencv_omnipara PROPERTIES EXPORT_NAME omnipara
                                                 VERSION ${PROJECT_VERSION}
                                                 SOVERSION ${PROJECT_VERSION_MAJOR})

# Installation: the library, the headers beside OpenCV's (include/opencv4/opencv2), a CMake
# package (find_package(omnipara), target omnipara::omnipara) and a pkg-config file.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(omnipara_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/omnipara)
install(TARGETS opencv_omnipara EXPORT omniparaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/opencv4)
install(EXPORT omniparaTargets NAMESPACE omnipara:: DESTINATION ${omnipara_cmake_dir})
configure_package_config_file(cmake/omniparaConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/omniparaConfig.cmake
                              INSTALL_DESTINATION ${omnipara_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/omniparaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/omniparaConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/omniparaConfigVersion.cmake
        DESTINATION ${omnipara_cmake_dir})
# The .pc file finds its prefix from its own place, so the installed tree can move.
file(RELATIVE_PATH omnipara_pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(cmake/omnipara.pc.in ${CMAKE_CURRENT_BINARY_DIR}/omnipara.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/omnipara.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
