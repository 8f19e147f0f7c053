file(GLOB shader_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.comp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.vert
     ${CMAKE_CURRENT_SOURCE_DIR}/*.frag)
list(SORT shader_sources)
vkg_embed_shaders(vkg_shaders ${shader_sources})
