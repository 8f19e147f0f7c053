// Row windows, shared by conv.comp and conv_transpose.comp: for a block whose columns are
// consecutive outputs of one row, each input channel's WINDOW consecutive inputs, fetched as
// 4-float texels from the RGBA32F view X, the texel holding the first one at `window_texel`
// and a row's channels p.W / 4 texels apart. The including shader declares X and the push
// block p (p.W: the row's length), defines WINDOW, WINDOW_TEXELS (texels a window spans,
// whatever its shift) and WINDOW_CHANNELS (channels a k step reads, at least 1: an array of
// no elements is not valid SPIR-V), then calls set_up_row_windows once and, per k step,
// fetch_row_windows and mask_row_windows with the window's shift as a constant, so every
// index is one and the arrays stay in registers.
#ifndef ROW_WINDOWS_GLSL
#define ROW_WINDOWS_GLSL

int window_texel;     // the texel holding the first window's first float
int last_texel;       // of the view: a window may reach past the tensor's ends into padding
uint window_inside;   // bit u: the window's input u lies inside the row
float window[WINDOW_CHANNELS][WINDOW_TEXELS * 4];  // one k step's windows

// The window starts at float `start` of X, `shift` floats into its texel, its input 0 at
// position `position` of its row.
void set_up_row_windows(int start, uint shift, int position) {
  window_texel = (start - int(shift)) >> 2;
  last_texel = textureSize(X) - 1;
  window_inside = 0;
  for (uint u = 0; u < WINDOW; ++u)
    if (uint(position + int(u)) < p.W) window_inside |= 1u << u;
}

// The windows of the k step's channels, from channel `channel` of the first window's row.
void fetch_row_windows(uint channel) {
  int first = window_texel + int(channel * (p.W / 4));
  for (uint cc = 0; cc < WINDOW_CHANNELS; ++cc)
    for (uint t = 0; t < WINDOW_TEXELS; ++t) {
      vec4 v = texelFetch(X, clamp(first + int(cc * (p.W / 4) + t), 0, last_texel));
      window[cc][4 * t] = v.x; window[cc][4 * t + 1] = v.y;
      window[cc][4 * t + 2] = v.z; window[cc][4 * t + 3] = v.w;
    }
}

// Zeroes the inputs outside the row: input u is float shift + u of a window.
void mask_row_windows(uint shift) {
  for (uint cc = 0; cc < WINDOW_CHANNELS; ++cc)
    for (uint u = 0; u < WINDOW; ++u)
      if (((window_inside >> u) & 1u) == 0) window[cc][shift + u] = 0.0;
}

#endif
