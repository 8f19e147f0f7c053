#version 450
// SMPL-X kinematic chain, one invocation per frame (55 joints in parent-first order):
// Rodrigues rotations, the pose feature (R - I of joints 1..54) written into the frame's
// coefficient row for the blend-shape GEMM, the skinning transforms A_j = [G_j | t_j - G_j J_j]
// and the posed joints (translation added).
layout(local_size_x = 64) in;

layout(binding = 0) readonly buffer Poses { float poses[]; };  // [T, 165] axis-angle
layout(binding = 1) readonly buffer RestJoints { float J[]; };  // [T, joint_stride]
layout(binding = 2) readonly buffer Translation { float trans[]; };  // [T, 3]
layout(binding = 3) readonly buffer Parents { int parents[]; };  // [55]
layout(binding = 4) writeonly buffer Coefficients { float coeffs[]; };  // [T, coeff_stride]
layout(binding = 5) writeonly buffer Transforms { vec4 A[]; };  // [T, 55, 3] rows of 3x4
layout(binding = 6) writeonly buffer PosedJoints { float joints[]; };  // [T, 127, 3]

layout(push_constant) uniform Push {
  uint frames;
  uint joint_stride;
  uint coeff_stride;
  uint feature_offset;
} p;

const int kJoints = 55;
const int kAllJoints = 127;

// R = I + sin(theta) K + (1 - cos(theta)) K^2, theta = |r + 1e-8|, K = [r / theta]x; K^2 is
// formed as k k^T - |k|^2 I, which is the same matrix.
mat3 rodrigues(vec3 r) {
  vec3 e = r + vec3(1e-8);
  float theta = sqrt(dot(e, e));
  vec3 k = r / theta;
  float s = sin(theta), c = 1.0 - cos(theta);
  mat3 K = mat3(0.0, k.z, -k.y,   // column 0
                -k.z, 0.0, k.x,   // column 1
                k.y, -k.x, 0.0);  // column 2
  mat3 K2 = outerProduct(k, k) - dot(k, k) * mat3(1.0);
  return mat3(1.0) + s * K + c * K2;
}

void main() {
  uint t = gl_GlobalInvocationID.x;
  if (t >= p.frames) return;
  mat3 G[kJoints];
  vec3 Gt[kJoints];
  uint pose_base = t * 165u, joint_base = t * p.joint_stride;
  uint feature_base = t * p.coeff_stride + p.feature_offset;
  for (int j = 0; j < kJoints; ++j) {
    uint q = pose_base + 3u * uint(j);
    mat3 R = rodrigues(vec3(poses[q], poses[q + 1u], poses[q + 2u]));
    if (j > 0) {
      uint f = feature_base + 9u * uint(j - 1);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          coeffs[f + uint(3 * row + col)] = R[col][row] - (row == col ? 1.0 : 0.0);
    }
    uint jj = joint_base + 3u * uint(j);
    vec3 Jj = vec3(J[jj], J[jj + 1u], J[jj + 2u]);
    int parent = parents[j];
    if (parent < 0) {
      G[j] = R;
      Gt[j] = Jj;
    } else {
      uint jp = joint_base + 3u * uint(parent);
      vec3 rel = Jj - vec3(J[jp], J[jp + 1u], J[jp + 2u]);
      G[j] = G[parent] * R;
      Gt[j] = G[parent] * rel + Gt[parent];
    }
    vec3 offset = Gt[j] - G[j] * Jj;
    uint a = (t * uint(kJoints) + uint(j)) * 3u;
    for (int row = 0; row < 3; ++row)
      A[a + uint(row)] = vec4(G[j][0][row], G[j][1][row], G[j][2][row], offset[row]);
    uint o = (t * uint(kAllJoints) + uint(j)) * 3u;
    for (int c = 0; c < 3; ++c) joints[o + uint(c)] = Gt[j][c] + trans[3u * t + uint(c)];
  }
}
