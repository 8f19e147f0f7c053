vkg_add_test(render_test
  SOURCES skinning_test.cpp
  LIBS vkg_render vkg_body_test_common vkg_test_common)
vkg_add_test(raster_test
  SOURCES raster_test.cpp yuv420_test.cpp growing_motion_test.cpp
  LIBS vkg_render vkg_body_test_common vkg_test_common)
vkg_add_test(sheets_test
  SOURCES sheets_test.cpp
  LIBS vkg_render vkg_body_test_common vkg_test_common)
vkg_add_test(skin_command_test SOURCES skin_command_test.cpp LIBS vkg_body)
target_compile_definitions(skin_command_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(skin_command_test vkgesture)
vkg_add_test(render_command_test SOURCES render_command_test.cpp LIBS vkg_body)
target_compile_definitions(render_command_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(render_command_test vkgesture)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
vkg_add_test(chart_test SOURCES chart_test.cpp LIBS vkg_render ${OpenCV_LIBS})
target_include_directories(chart_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
