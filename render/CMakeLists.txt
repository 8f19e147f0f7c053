add_library(vkg_render camera.cpp raster.cpp skinning.cpp)
vkg_target_defaults(vkg_render)
target_link_libraries(vkg_render PUBLIC vkg_runtime vkg_body)
