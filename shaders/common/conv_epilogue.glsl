// What a forward convolution applies to each output before storing it, in an inference
// pass: the activation that follows the layer, then BatchNorm on its running statistics.
// The table's "conv -> LReLU -> BN" then reads and writes its output once instead of three
// times, in one dispatch instead of three. The formulas are eltwise.comp's and
// batchnorm.comp's (inference), so fused and separate passes compute the same values.
//
// The including shader declares the specialization constants ACTIVATE (bool), SLOPE
// (float: LeakyReLU's negative slope, 0 for ReLU) and NORMALIZE (bool), and its push block
// `p` the members offset_gamma, offset_beta, offset_mean, offset_var (elements) and eps.

layout(binding = 4) uniform samplerBuffer Gamma;
layout(binding = 5) uniform samplerBuffer Beta;
layout(binding = 6) uniform samplerBuffer RunningMean;
layout(binding = 7) uniform samplerBuffer RunningVar;

// Output channel o's normalisation: y = (v - mean) * scale + shift.
struct Normalization {
  float mean, scale, shift;
};

Normalization normalization_of(uint o) {
  Normalization n = Normalization(0.0, 1.0, 0.0);
  if (NORMALIZE) {
    n.mean = texelFetch(RunningMean, int(p.offset_mean + o)).x;
    float invstd = 1.0 / sqrt(texelFetch(RunningVar, int(p.offset_var + o)).x + p.eps);
    n.scale = texelFetch(Gamma, int(p.offset_gamma + o)).x * invstd;
    n.shift = texelFetch(Beta, int(p.offset_beta + o)).x;
  }
  return n;
}

float epilogue(Normalization n, float v) {
  if (ACTIVATE) v = v > 0.0 ? v : SLOPE * v;
  if (NORMALIZE) v = (v - n.mean) * n.scale + n.shift;
  return v;
}
