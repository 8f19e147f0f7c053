#pragma once
// The network's parameter vector per frame (docs/design.md "Parameter vector per frame"), the
// contract between the dataset and the audio2gestures model:
//
//   [ 0, 10)  face: SMPL-X expression coefficients 0..9
//   [10, 42)  body latent: 32 PCA coefficients of the 63 body axis-angle values (body_basis.h)
//   [42, 45)  jaw: axis-angle
//   [45, 48)  translation (standing speakers only)
//   then      left hand: 12 PCA coefficients through the model's hands_componentsl/hands_meanl
//   then      right hand: 12, likewise
//
// 69 values (72 standing). The pose P the network is conditioned on is everything after the
// face: body ‖ hands, 59 (62) values; the body decoder predicts the first 35 (38) values of P
// and the hand decoder the last 24.
namespace vkg::speaker {

inline constexpr int kFaceParams = 10;
inline constexpr int kBodyLatent = 32;
inline constexpr int kJawParams = 3;
inline constexpr int kTranslationParams = 3;
inline constexpr int kHandPca = 12;
inline constexpr int kWindow = 128;  // frames per network window
inline constexpr double kFrameRate = 30.0;

struct ParameterLayout {
  bool standing = false;

  static constexpr int face() { return 0; }
  static constexpr int body() { return kFaceParams; }
  static constexpr int jaw() { return body() + kBodyLatent; }
  int translation() const { return jaw() + kJawParams; }  // valid only when standing
  int left_hand() const { return jaw() + kJawParams + (standing ? kTranslationParams : 0); }
  int right_hand() const { return left_hand() + kHandPca; }
  int size() const { return right_hand() + kHandPca; }
  // The pose P: [pose_begin(), size()).
  static constexpr int pose_begin() { return body(); }
  int pose_size() const { return size() - pose_begin(); }
  int body_decoder_size() const { return left_hand() - body(); }
  static constexpr int hand_decoder_size() { return 2 * kHandPca; }
};

}  // namespace vkg::speaker
