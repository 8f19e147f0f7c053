// Kernels read through uniform texel buffers rather than storage buffers: lavapipe turns a
// texel fetch into one gather, but a storage-buffer load whose address differs by lane into
// much slower code, above all without AVX-512 (LeakyReLU forward + backward, bench, 2 threads:
// 3.77 -> 0.56 ms under AVX2, 0.89 -> 0.60 ms under AVX-512). Binding::TexelFloat gives an R32F
// view (read_float), Binding::TexelFloat4 an RGBA32F one (texelFetch for four values,
// read_quad_float for one).
#ifndef TEXEL_READS_GLSL
#define TEXEL_READS_GLSL

float read_float(samplerBuffer floats, uint i) {
  return texelFetch(floats, int(i)).x;
}

float read_quad_float(samplerBuffer quads, uint i) {
  return texelFetch(quads, int(i >> 2))[i & 3u];
}

#endif
