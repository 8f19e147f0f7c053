// Where output sample t of a linear resampling from n_in to n_out samples reads, as
// F.interpolate(mode="linear", align_corners=False): s = max((t + 0.5) * n_in / n_out - 0.5, 0),
// output = (1 - lambda) * in[i0] + lambda * in[i1] with i0 = floor(s), lambda = s - i0,
// i1 = min(i0 + 1, n_in - 1). s is evaluated exactly in integers as
// ((2t + 1) * n_in - n_out) / (2 * n_out), so i0 never suffers a rounding step.
#ifndef LINEAR_SOURCE_GLSL
#define LINEAR_SOURCE_GLSL

void linear_source(uint t, uint n_in, uint n_out, out uint i0, out uint i1, out float lambda) {
  int num = int((2 * t + 1) * n_in) - int(n_out);
  uint den = 2 * n_out;
  if (num <= 0) {
    i0 = 0;
    lambda = 0.0;
  } else {
    i0 = uint(num) / den;
    lambda = float(uint(num) - i0 * den) / float(den);
  }
  i1 = min(i0 + 1, n_in - 1);
}

#endif
