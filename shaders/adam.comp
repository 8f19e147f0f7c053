#version 450
#extension GL_GOOGLE_include_directive : require
// One Adam step over a flat parameter buffer, as torch.optim.Adam (no amsgrad):
//   g = grad + weight_decay * param
//   m = beta1 * m + (1 - beta1) * g;  v = beta2 * v + (1 - beta2) * g^2
//   param -= step_size * m / (sqrt(v) / sqrt(1 - beta2^t) + eps),  step_size = lr / (1 - beta1^t)
// The step t and the values that depend on it are read from a small host-written buffer,
// so one recorded dispatch serves every step; t == 0 (never advanced) leaves all unchanged.
// Each buffer is also viewed as vec4s (quads.glsl): four values per access where every
// offset allows. The parameters and both moments are read through texel views of the same
// bytes their storage bindings write (texel_reads.glsl): each invocation reads its values
// before it writes them, and no other invocation touches them.
layout(local_size_x = 256) in;
layout(binding = 0) writeonly buffer Param { float param[]; };
layout(binding = 0) writeonly buffer Param4 { vec4 param4[]; };
layout(binding = 1) uniform samplerBuffer Grad4;
layout(binding = 2) writeonly buffer M { float m[]; };
layout(binding = 2) writeonly buffer M4 { vec4 m4[]; };
layout(binding = 3) writeonly buffer V { float v[]; };
layout(binding = 3) writeonly buffer V4 { vec4 v4[]; };
layout(binding = 4) readonly buffer Step {
  uint t;
  float step_size;
  float bias_correction2_sqrt;
} step;
layout(binding = 5) uniform samplerBuffer ParamIn4;
layout(binding = 6) uniform samplerBuffer MIn4;
layout(binding = 7) uniform samplerBuffer VIn4;
#include "adam_push.h"
#include "quads.glsl"

void main() {
  if (step.t == 0) return;
  float step_size = step.step_size;
  float bc2_sqrt = step.bias_correction2_sqrt;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  uint quads = quads_of(p.count, p.offset_param | p.offset_grad | p.offset_m | p.offset_v |
                                      p.offset_param_in | p.offset_m_in | p.offset_v_in);
  for (uint q = gl_GlobalInvocationID.x; q < quads; q += stride) {
    vec4 w = texelFetch(ParamIn4, int(p.offset_param_in / 4 + q));
    vec4 g = texelFetch(Grad4, int(p.offset_grad / 4 + q)) + p.weight_decay * w;
    vec4 mi = p.beta1 * texelFetch(MIn4, int(p.offset_m_in / 4 + q)) + p.one_minus_beta1 * g;
    vec4 vi = p.beta2 * texelFetch(VIn4, int(p.offset_v_in / 4 + q)) + p.one_minus_beta2 * g * g;
    m4[p.offset_m / 4 + q] = mi;
    v4[p.offset_v / 4 + q] = vi;
    param4[p.offset_param / 4 + q] = w - step_size * mi / (sqrt(vi) / bc2_sqrt + p.eps);
  }
  for (uint i = quads * 4 + gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float w = read_quad_float(ParamIn4, p.offset_param_in + i);
    float g = read_quad_float(Grad4, p.offset_grad + i) + p.weight_decay * w;
    float mi = p.beta1 * read_quad_float(MIn4, p.offset_m_in + i) + p.one_minus_beta1 * g;
    float vi = p.beta2 * read_quad_float(VIn4, p.offset_v_in + i) + p.one_minus_beta2 * g * g;
    m[p.offset_m + i] = mi;
    v[p.offset_v + i] = vi;
    param[p.offset_param + i] = w - step_size * mi / (sqrt(vi) / bc2_sqrt + p.eps);
  }
}
