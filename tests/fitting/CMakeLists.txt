vkg_add_test(fitting_test
  SOURCES joint_jacobian_test.cpp openpose_test.cpp synthetic_keypoints_test.cpp
    smooth_motion_test.cpp priors_test.cpp fit_folder_test.cpp
  LIBS vkg_fitting vkg_body_test_common)
vkg_add_test(fitter_test SOURCES fitter_test.cpp LIBS vkg_fitting vkg_body_test_common)
# The fit of the synthetic speaker (espeak-ng makes its speech), as the demo fits it.
vkg_add_test(speaker_fit_test SOURCES speaker_fit_test.cpp
  LIBS vkg_fitting vkg_synthetic vkg_body_test_common)
vkg_add_test(fit_command_test SOURCES fit_command_test.cpp LIBS vkg_fitting)
target_compile_definitions(fit_command_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(fit_command_test vkgesture)

# Command-line failures: bad keypoint folders and files exit 2 with one line naming them.
vkg_add_cli_failure_test(cli_fit_missing_keypoints REGEX "absent_kp: not a folder"
  ARGS fit --model body.npz --keypoints absent_kp --out m.npz)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bad_kp ${CMAKE_CURRENT_BINARY_DIR}/empty_kp)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_kp/clip_000000000000_keypoints.json
  "{\"people\":[{\"pose_keypoints_2d\":[1,2,3]}]}")
add_test(NAME cli_fit_model COMMAND vkgesture make-model --out ${CMAKE_CURRENT_BINARY_DIR}/body.npz)
set_tests_properties(cli_fit_model PROPERTIES FIXTURES_SETUP fit_body_model)
vkg_add_cli_failure_test(cli_fit_wrong_length REGEX
  "clip_000000000000_keypoints.json: people\\[0\\].pose_keypoints_2d: expected 75 values"
  ARGS fit --model body.npz --keypoints bad_kp --out m.npz)
vkg_add_cli_failure_test(cli_fit_empty_folder REGEX "empty_kp: no \\*_keypoints.json files"
  ARGS fit --model body.npz --keypoints empty_kp --out m.npz)
vkg_add_cli_failure_test(cli_make_keypoints_no_motion REGEX "exactly one of --motion and --scripted"
  ARGS make-keypoints --model body.npz --out kp)
vkg_add_cli_failure_test(cli_fit_bad_posture CODE 2 REGEX "--posture: kneeling not in"
  ARGS fit --model body.npz --keypoints empty_kp --out m.npz --posture kneeling)
set_tests_properties(cli_fit_missing_keypoints cli_fit_wrong_length cli_fit_empty_folder cli_make_keypoints_no_motion
                     PROPERTIES FIXTURES_REQUIRED fit_body_model)
