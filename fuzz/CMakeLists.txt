# libFuzzer harnesses (OMNIPARA_BUILD_FUZZERS, clang): one program per entry point, built in
# the sanitizer build. scripts/test_fuzz.sh runs each for a bounded time from its seed corpus
# in corpus/<harness>/. Each also gets a ctest that replays its corpus once, so the inputs
# that once crashed stay tested by every sanitizer run.
find_package(OpenCV 4 REQUIRED COMPONENTS core)
find_package(OpenCV 4 REQUIRED COMPONENTS imgproc)
set(omnipara_fuzzers fuzz_calibrate fuzz_camera_file fuzz_detect_line_images fuzz_points_file
                     fuzz_unwarp_maps fuzz_unwarper)
foreach(harness ${omnipara_fuzzers})
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE opencv_omnipara opencv_core opencv_imgproc)
  target_compile_options(${harness} PRIVATE -Wall -Wextra)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  if(OMNIPARA_BUILD_TESTS)
    # libFuzzer runs each file of the folder once (-runs=0 after loading it) and stops at the
    # first crash.
    add_test(NAME Fuzz.${harness}.Corpus
             COMMAND ${harness} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
  endif()
endforeach()
