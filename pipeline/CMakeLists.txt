# pipeline/: the commands that chain every module (speak, demo), as libraries the CLI, the
# bench and the tests share.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(vkg_pipeline demo.cpp demo_report.cpp loss_chart.cpp side_by_side.cpp speech_video.cpp)
vkg_target_defaults(vkg_pipeline)
target_include_directories(vkg_pipeline SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vkg_pipeline PUBLIC vkg_gesture vkg_render vkg_audio vkg_speaker vkg_metrics
  vkg_synthetic vkg_fitting
  PRIVATE ${OpenCV_LIBS})
