find_package(Ceres REQUIRED)
add_library(vkg_fitting openpose.cpp synthetic_keypoints.cpp joint_jacobian.cpp keypoint_cost.cpp
  fitter.cpp smooth_motion.cpp fit_folder.cpp accuracy.cpp)
vkg_target_defaults(vkg_fitting)
target_link_libraries(vkg_fitting PUBLIC vkg_body vkg_io Ceres::ceres nlohmann_json::nlohmann_json)
