# The programs that reproduce the paper's experiments and measure the module, built into bin/
# beside the tools of samples/; they share its sample_utils.hpp and calibrate_image.cpp.
foreach(sample omnipara_simulate omnipara_experiments omnipara_accuracy omnipara_rectify_noise)
  add_executable(${sample} ${sample}.cpp)
  target_link_libraries(${sample} PRIVATE opencv_omnipara opencv_core opencv_imgproc opencv_imgcodecs)
  target_compile_options(${sample} PRIVATE -Wall -Wextra)
endforeach()

# The paper's Table 1 on the bundled renders, beside cv::omnidir (opencv_ccalib).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ccalib)
add_executable(omnipara_table1 omnipara_table1.cpp ../calibrate_image.cpp)
target_link_libraries(omnipara_table1 PRIVATE opencv_omnipara opencv_core opencv_imgproc
                                              opencv_imgcodecs opencv_calib3d opencv_ccalib)
target_compile_definitions(omnipara_table1 PRIVATE OMNIPARA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(omnipara_table1 PRIVATE -Wall -Wextra)
