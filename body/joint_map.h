#pragma once
// SMPL-X joint numbering and the maps from its 127-joint set to OpenPose keypoints
// (facts from the SMPL-X and OpenPose documentation, see docs/references.md).
//
// The 127 joints: 0..54 the kinematic joints, 55..75 the 21 vertex joints below, 76..126 the
// 51 static face landmarks (barycentric points of lmk_faces_idx on the posed mesh).
#include <array>

namespace vkg::body {

inline constexpr int kVertexJoints = 21;
inline constexpr int kFaceLandmarks = 51;
inline constexpr int kAllJoints = 55 + kVertexJoints + kFaceLandmarks;  // 127
inline constexpr int kFirstVertexJoint = 55;
inline constexpr int kFirstLandmarkJoint = kFirstVertexJoint + kVertexJoints;  // 76

// Parent of each joint (-1 for the pelvis); every parent precedes its children.
inline constexpr std::array<int, 55> kSmplxParents = {
    -1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  9,  9,  12, 13, 14, 16,
    17, 18, 19, 15, 15, 15, 20, 25, 26, 20, 28, 29, 20, 31, 32, 20, 34, 35, 20,
    37, 38, 21, 40, 41, 21, 43, 44, 21, 46, 47, 21, 49, 50, 21, 52, 53};

// Joints 0..21 are the body; within each hand the fingers come index, middle, pinky, ring,
// thumb, three joints each from the knuckle outwards.
inline constexpr std::array<const char*, 55> kSmplxJointNames = {
    "pelvis",        "left_hip",       "right_hip",    "spine1",
    "left_knee",     "right_knee",     "spine2",       "left_ankle",
    "right_ankle",   "spine3",         "left_foot",    "right_foot",
    "neck",          "left_collar",    "right_collar", "head",
    "left_shoulder", "right_shoulder", "left_elbow",   "right_elbow",
    "left_wrist",    "right_wrist",    "jaw",          "left_eye",
    "right_eye",     "left_index1",    "left_index2",  "left_index3",
    "left_middle1",  "left_middle2",   "left_middle3", "left_pinky1",
    "left_pinky2",   "left_pinky3",    "left_ring1",   "left_ring2",
    "left_ring3",    "left_thumb1",    "left_thumb2",  "left_thumb3",
    "right_index1",  "right_index2",   "right_index3", "right_middle1",
    "right_middle2", "right_middle3",  "right_pinky1", "right_pinky2",
    "right_pinky3",  "right_ring1",    "right_ring2",  "right_ring3",
    "right_thumb1",  "right_thumb2",   "right_thumb3"};

// Vertex ids of joints 55..75 on the SMPL-X mesh (the procedural model puts its vertices
// with these ids at the same anatomical places).
inline constexpr std::array<int, kVertexJoints> kVertexJointIds = {
    9120,                           // 55 nose
    9929, 9448,                     // 56 right eye, 57 left eye
    616,  6,                        // 58 right ear, 59 left ear
    5770, 5780, 8846,               // 60 left big toe, 61 left small toe, 62 left heel
    8463, 8474, 8635,               // 63 right big toe, 64 right small toe, 65 right heel
    5361, 4933, 5058, 5169, 5286,   // 66..70 left thumb, index, middle, ring, pinky tips
    8079, 7669, 7794, 7905, 8022};  // 71..75 right thumb, index, middle, ring, pinky tips

inline constexpr int kHighestVertexJointId = 9929;

// OpenPose BODY_25 point i is SMPL-X joint kBody25[i]: 0 nose, 1 neck, 2..4 right arm,
// 5..7 left arm, 8 mid hip, 9..11 right leg, 12..14 left leg, 15/16 eyes, 17/18 ears,
// 19..21 left foot, 22..24 right foot.
inline constexpr std::array<int, 25> kBody25 = {55, 12, 17, 19, 21, 16, 18, 20, 0,  2,  5,  8, 1,
                                                4,  7,  56, 57, 58, 59, 60, 61, 62, 63, 64, 65};

// OpenPose hand point i (wrist, then thumb, index, middle, ring, pinky, base to tip).
inline constexpr std::array<int, 21> kLeftHand21 = {20, 37, 38, 39, 66, 25, 26, 27, 67, 28, 29,
                                                    30, 68, 34, 35, 36, 69, 31, 32, 33, 70};
inline constexpr std::array<int, 21> kRightHand21 = {21, 52, 53, 54, 71, 40, 41, 42, 72, 43, 44,
                                                     45, 73, 49, 50, 51, 74, 46, 47, 48, 75};

// OpenPose face points 17..67 (brows, nose, eyes, mouth; not the jaw contour 0..16 nor the
// pupils 68/69) are SMPL-X joints 76..126 in order.
inline constexpr int kFirstOpenPoseFacePoint = 17;
inline constexpr int openpose_face_to_joint(int face_point) {
  return face_point - kFirstOpenPoseFacePoint + kFirstLandmarkJoint;
}

}  // namespace vkg::body
