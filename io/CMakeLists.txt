add_library(vkg_io atomic_file.cpp npy.cpp)
vkg_target_defaults(vkg_io)
