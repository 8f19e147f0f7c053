find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(vkg_render camera.cpp chart.cpp compose.cpp frame_ring.cpp keypoints.cpp pictures.cpp raster.cpp render_motion.cpp
  sheets.cpp skinning.cpp yuv420.cpp ffmpeg_process.cpp video.cpp video_reader.cpp
  reference/raster.cpp reference/yuv420.cpp)
vkg_target_defaults(vkg_render)
target_include_directories(vkg_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# keypoints.h draws fitting/openpose.h's PersonKeypoints (a plain struct): no link to vkg_fitting.
target_link_libraries(vkg_render PUBLIC vkg_runtime vkg_body vkg_io PRIVATE ${OpenCV_LIBS})
