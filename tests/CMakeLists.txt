find_package(GTest REQUIRED)
# cv::omnidir (opencv_ccalib, Debian's libopencv-contrib-dev) is the reference for the model.
find_package(OpenCV 4 REQUIRED COMPONENTS core ccalib imgcodecs)

file(GLOB omnipara_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT OMNIPARA_BUILD_RENDERER)
  list(FILTER omnipara_test_sources EXCLUDE REGEX "test_renderer[.]cpp$")
endif()
add_executable(omnipara_tests ${omnipara_test_sources})
target_link_libraries(omnipara_tests PRIVATE opencv_omnipara opencv_core opencv_ccalib
                                             opencv_imgproc opencv_calib3d opencv_imgcodecs
                                             GTest::gtest GTest::gtest_main)
target_compile_options(omnipara_tests PRIVATE -Wall -Wextra)
if(OMNIPARA_BUILD_RENDERER)
  find_package(OpenCV 4 REQUIRED COMPONENTS imgproc videoio)
  target_link_libraries(omnipara_tests PRIVATE omnipara_renderer opencv_imgproc opencv_videoio)
  target_compile_definitions(omnipara_tests PRIVATE OMNIPARA_HAVE_RENDERER)
endif()
target_compile_definitions(omnipara_tests PRIVATE
  OMNIPARA_SAMPLES_DIR="$<TARGET_FILE_DIR:omnipara_calibrate>"
  OMNIPARA_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  OMNIPARA_REAL_DIR="${PROJECT_SOURCE_DIR}/../shared/real")
include(GoogleTest)
gtest_discover_tests(omnipara_tests)

# The unwarping kernels are compiled for several instruction sets and the widest that the CPU
# has runs. Run their tests once more for each narrower one: OPENCV_CPU_DISABLE makes
# cv::checkHardwareSupport deny the features it names. Without AVX-512 VBMI, the raw AVX-512
# kernels run and tables take no windows (useByteWindows).
set(omnipara_unwarp_tests "UnwarpKernels.*:InitUnwarpMaps.*:Unwarper.*:UnwarperView.*")
add_test(NAME UnwarpKernels.NoVBMI COMMAND omnipara_tests --gtest_filter=${omnipara_unwarp_tests})
set_tests_properties(UnwarpKernels.NoVBMI PROPERTIES ENVIRONMENT "OPENCV_CPU_DISABLE=AVX512VBMI")
add_test(NAME UnwarpKernels.AVX2 COMMAND omnipara_tests --gtest_filter=${omnipara_unwarp_tests})
set_tests_properties(UnwarpKernels.AVX2 PROPERTIES ENVIRONMENT "OPENCV_CPU_DISABLE=AVX512-SKX")
add_test(NAME UnwarpKernels.Baseline COMMAND omnipara_tests --gtest_filter=${omnipara_unwarp_tests})
set_tests_properties(UnwarpKernels.Baseline PROPERTIES
                     ENVIRONMENT "OPENCV_CPU_DISABLE=AVX512-SKX,AVX2")
# And once with the universal-intrinsics kernels in the widest instruction set: where it is
# AVX-512, these replace the raw-intrinsics ones (unwarp_kernels_avx512.hpp).
add_test(NAME UnwarpKernels.Universal COMMAND omnipara_tests --gtest_filter=${omnipara_unwarp_tests})
set_tests_properties(UnwarpKernels.Universal PROPERTIES ENVIRONMENT "OMNIPARA_UNIVERSAL_INTRINSICS=1")
