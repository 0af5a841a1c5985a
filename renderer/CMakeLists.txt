# omnipara_renderer: a ray tracer of the paracatadioptric device (Embree 3) that writes images
# (OpenImageIO), videos (OpenCV videoio) and their ground truth. It lives outside modules/
# because OpenCV's own build takes every folder there for a module; the core module and
# its OpenCV/Python build never see it.
find_package(embree 3 REQUIRED)
# Debian 12's OpenImageIOConfig.cmake names /usr/bin/iconvert, which libopenimageio-dev does
# not install (it is in openimageio-tools), and then fails: find the library directly.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)

file(GLOB omnipara_renderer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(omnipara_renderer STATIC ${omnipara_renderer_sources})
add_library(omnipara::renderer ALIAS omnipara_renderer)
target_include_directories(omnipara_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(omnipara_renderer
  PUBLIC opencv_omnipara opencv_core
  PRIVATE opencv_imgproc opencv_videoio embree ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
target_include_directories(omnipara_renderer PRIVATE ${OIIO_INCLUDE_DIR})
target_compile_options(omnipara_renderer PRIVATE -Wall -Wextra)
