# Standalone build of omnipara against the system's OpenCV (Debian 12: 4.6).
# Inside OpenCV's own build the module is picked up through OPENCV_EXTRA_MODULES_PATH
# instead, and only modules/omnipara/CMakeLists.txt is read.
cmake_minimum_required(VERSION 3.16)
project(omnipara VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(OMNIPARA_BUILD_SAMPLES "Build the sample programs into bin/" ON)
option(OMNIPARA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMNIPARA_BUILD_PERF "Build the Google Benchmark programs into bin/" ON)
option(OMNIPARA_BUILD_RENDERER "Build the Embree/OpenImageIO renderer, omnipara_render and its tests" ON)
option(OMNIPARA_BUILD_PYTHON "Build cv2 for Python with every module of the system's OpenCV and omnipara (python/; needs OPENCV_SOURCE_DIR)" OFF)
option(BUILD_SHARED_LIBS "Build opencv_omnipara as a shared library" ON)

option(OMNIPARA_SANITIZE "Build the library, samples and tests with AddressSanitizer and UndefinedBehaviorSanitizer (any report aborts)" OFF)
option(OMNIPARA_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (clang; implies OMNIPARA_SANITIZE)" OFF)

# Sanitizers (scripts/test_sanitizers.sh). -fno-sanitize-recover=all makes every UBSan report
# fatal. With the fuzzers, the same build serves both: everything gets libFuzzer's coverage
# instrumentation (fuzzer-no-link; the sanitizer runtimes give its callbacks a no-op default
# in the test programs) and only the harnesses link libFuzzer's main (fuzz/CMakeLists.txt).
if(OMNIPARA_SANITIZE OR OMNIPARA_BUILD_FUZZERS)
  set(omnipara_sanitizers address,undefined)
  if(OMNIPARA_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR "OMNIPARA_BUILD_FUZZERS needs clang (-fsanitize=fuzzer), "
                          "e.g. -DCMAKE_CXX_COMPILER=clang++-14")
    endif()
    set(omnipara_sanitizers ${omnipara_sanitizers},fuzzer-no-link)
  endif()
  add_compile_options(-fsanitize=${omnipara_sanitizers} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(modules/omnipara)
if(OMNIPARA_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(OMNIPARA_BUILD_RENDERER)
  add_subdirectory(renderer)
endif()

if(OMNIPARA_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

if(OMNIPARA_BUILD_PERF)
  find_package(benchmark REQUIRED)
  add_executable(omnipara_perf samples/bench/perf_calibration.cpp)
  target_link_libraries(omnipara_perf PRIVATE opencv_omnipara opencv_core benchmark::benchmark)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc ccalib)
  add_executable(omnipara_perf_unwarp samples/bench/perf_unwarp.cpp)
  target_link_libraries(omnipara_perf_unwarp PRIVATE opencv_omnipara opencv_core opencv_imgproc
                                                     opencv_ccalib benchmark::benchmark)
  find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
  add_executable(omnipara_perf_detect samples/bench/perf_detect.cpp)
  target_link_libraries(omnipara_perf_detect PRIVATE opencv_omnipara opencv_core opencv_imgproc
                                                     opencv_imgcodecs benchmark::benchmark)
  target_compile_definitions(omnipara_perf_detect PRIVATE
                             OMNIPARA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  if(OMNIPARA_BUILD_RENDERER)
    add_executable(omnipara_perf_render samples/bench/perf_render.cpp)
    target_link_libraries(omnipara_perf_render PRIVATE omnipara_renderer benchmark::benchmark)
  endif()
endif()

if(OMNIPARA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(OMNIPARA_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
