# Sample programs, built into bin/.
foreach(sample omnipara_calibrate omnipara_simulate omnipara_experiments omnipara_accuracy
               omnipara_rectify omnipara_rectify_noise)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE opencv_omnipara opencv_core opencv_imgproc opencv_imgcodecs)
  target_compile_options(${sample} PRIVATE -Wall -Wextra)
endforeach()

# The image-side tools: they read and write videos too.
foreach(sample omnipara_unwarp omnipara_synth_video)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE opencv_omnipara opencv_core opencv_imgproc opencv_imgcodecs
                                          opencv_videoio)
  target_compile_options(${sample} PRIVATE -Wall -Wextra)
endforeach()
if(OMNIPARA_BUILD_RENDERER)
  add_executable(omnipara_render omnipara_render.cpp)
  target_link_libraries(omnipara_render PRIVATE omnipara_renderer opencv_core opencv_imgproc)
  target_compile_options(omnipara_render PRIVATE -Wall -Wextra)
endif()
