add_library(vkg_nn ops/eltwise.cpp reference/eltwise.cpp)
vkg_target_defaults(vkg_nn)
target_link_libraries(vkg_nn PUBLIC vkg_runtime Eigen3::Eigen)
