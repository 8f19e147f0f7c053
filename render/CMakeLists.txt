add_library(vkg_render skinning.cpp)
vkg_target_defaults(vkg_render)
target_link_libraries(vkg_render PUBLIC vkg_runtime vkg_body)
