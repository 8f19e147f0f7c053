# The hazard tracker is its own library on the Vulkan headers alone, so its tests link no
# loader or device code.
add_library(vkg_hazards hazards.cpp)
vkg_target_defaults(vkg_hazards)
target_link_libraries(vkg_hazards PUBLIC Vulkan::Headers)

add_library(vkg_runtime
  allocator.cpp buffer.cpp device.cpp error.cpp fault.cpp fill.cpp gemm.cpp host_cpu.cpp instance.cpp keep_drivers_mapped.cpp pipeline.cpp profile.cpp
  commands.cpp descriptors.cpp graphics_pipeline.cpp image.cpp recorder.cpp render_pass.cpp spirv.cpp submit.cpp tile_profile.cpp reference/fill.cpp reference/gemm.cpp)
vkg_target_defaults(vkg_runtime)
target_link_libraries(vkg_runtime PUBLIC Vulkan::Vulkan vkg_io vkg_hazards PRIVATE vkg_shaders ${CMAKE_DL_LIBS})
