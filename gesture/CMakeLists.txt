# gesture/: the audio2gestures application on the nn/ engine: the model, discriminator, DR²
# step, trainer and training loop, generation, checkpoints and the model's evaluation.
file(GLOB gesture_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_library(vkg_gesture ${gesture_sources})
vkg_target_defaults(vkg_gesture)
target_link_libraries(vkg_gesture PUBLIC vkg_nn vkg_speaker vkg_metrics vkg_body vkg_audio
  PRIVATE nlohmann_json::nlohmann_json)
