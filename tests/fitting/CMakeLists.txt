vkg_add_test(fitting_test
  SOURCES joint_jacobian_test.cpp openpose_test.cpp synthetic_keypoints_test.cpp
  LIBS vkg_fitting vkg_body_test_common)
vkg_add_test(fitter_test SOURCES fitter_test.cpp LIBS vkg_fitting vkg_body_test_common)
