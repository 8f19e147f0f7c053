// Deterministic workgroup sums for 256-wide workgroups: every invocation passes its partial
// sum and receives the total, added in a fixed tree order (no float atomics), so a replay
// gives bit-identical results. Call in uniform control flow (it holds barrier()s).
#ifndef WORKGROUP_SUM_GLSL
#define WORKGROUP_SUM_GLSL

shared vec2 workgroup_partial[256];

vec2 workgroup_sum2(vec2 v) {
  uint l = gl_LocalInvocationID.x;
  workgroup_partial[l] = v;
  barrier();
  for (uint half_width = 128; half_width > 0; half_width >>= 1) {
    if (l < half_width) workgroup_partial[l] += workgroup_partial[l + half_width];
    barrier();
  }
  vec2 total = workgroup_partial[0];
  barrier();  // everyone has read the total before the array is reused
  return total;
}

float workgroup_sum(float v) { return workgroup_sum2(vec2(v, 0.0)).x; }

#endif
