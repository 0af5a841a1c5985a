# Sample programs, built into bin/.
foreach(sample omnipara_calibrate omnipara_simulate omnipara_experiments omnipara_accuracy
               omnipara_rectify omnipara_rectify_noise)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE opencv_omnipara opencv_core opencv_imgproc opencv_imgcodecs)
  target_compile_options(${sample} PRIVATE -Wall -Wextra)
endforeach()
# --image: detection, robust calibration and the overlay, in a file of their own.
target_sources(omnipara_calibrate PRIVATE calibrate_image.cpp)

# The paper's Table 1 on the bundled renders, beside cv::omnidir (opencv_ccalib).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ccalib)
add_executable(omnipara_table1 omnipara_table1.cpp calibrate_image.cpp)
target_link_libraries(omnipara_table1 PRIVATE opencv_omnipara opencv_core opencv_imgproc
                                              opencv_imgcodecs opencv_calib3d opencv_ccalib)
target_compile_definitions(omnipara_table1 PRIVATE OMNIPARA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(omnipara_table1 PRIVATE -Wall -Wextra)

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
