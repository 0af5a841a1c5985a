# The programs a user runs, built into bin/. The programs that reproduce the paper and measure
# the module are in paper/, the benchmarks in bench/ (the top-level CMakeLists.txt).
foreach(sample omnipara_calibrate omnipara_rectify)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE opencv_omnipara opencv_core opencv_imgproc opencv_imgcodecs)
  target_compile_options(${sample} PRIVATE -Wall -Wextra)
endforeach()
# --image: detection, robust calibration and the overlay, in a file of their own.
target_sources(omnipara_calibrate PRIVATE calibrate_image.cpp)

# The image-side tools: they read and write videos too.
foreach(sample omnipara_unwarp omnipara_synth_video)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE opencv_omnipara opencv_core opencv_imgproc opencv_imgcodecs
                                          opencv_videoio)
  target_compile_options(${sample} PRIVATE -Wall -Wextra)
endforeach()
# omnipara_unwarp decodes, unwarps and encodes in threads of their own (frame_pipeline.hpp).
find_package(Threads REQUIRED)
target_link_libraries(omnipara_unwarp PRIVATE Threads::Threads)
if(OMNIPARA_BUILD_RENDERER)
  add_executable(omnipara_render omnipara_render.cpp)
  target_link_libraries(omnipara_render PRIVATE omnipara_renderer opencv_core opencv_imgproc)
  target_compile_options(omnipara_render PRIVATE -Wall -Wextra)
endif()

add_subdirectory(paper)
