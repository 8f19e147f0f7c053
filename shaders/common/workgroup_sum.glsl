// Deterministic workgroup sums: every invocation passes its partial sum and receives the
// total, added in a fixed order (no float atomics), so a replay gives bit-identical results.
// Kernels that use it run WORKGROUP_SUM_WIDTH invocations per workgroup. Two levels of eight
// (two barriers) instead of a binary tree (eight): a CPU driver runs a workgroup's
// subgroups one after another between barriers, so each barrier costs a switch per subgroup.
// Call in uniform control flow (it holds barrier()s).
#ifndef WORKGROUP_SUM_GLSL
#define WORKGROUP_SUM_GLSL

#define WORKGROUP_SUM_WIDTH 64

shared vec2 workgroup_partial[WORKGROUP_SUM_WIDTH];
shared vec2 workgroup_eighths[8];

vec2 workgroup_sum2(vec2 v) {
  uint l = gl_LocalInvocationID.x;
  workgroup_partial[l] = v;
  barrier();
  if (l < 8) {
    vec2 s = vec2(0.0);
    for (uint i = 0; i < 8; ++i) s += workgroup_partial[l * 8 + i];
    workgroup_eighths[l] = s;
  }
  barrier();
  // A next call writes workgroup_eighths only after its first barrier, which every
  // invocation reaches after reading these: no third barrier is needed.
  vec2 total = vec2(0.0);
  for (uint i = 0; i < 8; ++i) total += workgroup_eighths[i];
  return total;
}

float workgroup_sum(float v) { return workgroup_sum2(vec2(v, 0.0)).x; }

#endif
