#pragma once
// Audio onsets from the waveform, measured the way the co-speech gesture field measures them
// for its beat-consistency score (BEAT/EMAGE's evaluation tools call librosa's
// `onset.onset_detect(y, sr=16000, hop_length=512)` with its defaults). This is a measuring
// instrument, deliberately independent of prosody.h: the synthetic speaker gestures on the
// prosody onsets, so judging its motion against them would be circular.
//
// What is computed, following librosa 0.10's defaults:
//   spectrogram  frames every `hop` samples, centred: frame t is centred on sample t * hop,
//                the signal padded with fft/2 zeros on both sides ("constant" padding, the
//                default since librosa 0.10; earlier versions reflected), so a clip of n
//                samples has n / hop + 1 frames. Periodic Hann window of `fft` samples,
//                unnormalised DFT, power |X|^2.
//   mel          `mels` triangular filters on the Slaney mel scale (linear below 1 kHz,
//                logarithmic above), edges spread evenly in mel from 0 Hz to sr / 2, each
//                scaled to unit area (Slaney normalisation): librosa.filters.mel defaults.
//   dB           10 log10(max(S, 1e-10)) (reference 1, so absolute), then clipped to at most
//                80 dB below the clip's maximum.
//   flux         for frame t >= 1: the mean over bands of max(0, S[t] - S[t-1]) (lag 1).
//   alignment    librosa shifts the flux later by lag + fft / (2 hop) frames (3 at the
//                defaults) with zeros in front, then cuts it to the number of frames:
//                envelope[k] = flux(k - 2). The shift compensates for the wide window, whose
//                leading edge reaches an event about half a window before its centre does.
//   normalise    the envelope minus its minimum, divided by its maximum; none when it is 0.
//   peaks        frame n is an onset when x[n] = max x[n - pre_max, n + post_max),
//                x[n] >= mean x[n - pre_avg, n + post_avg) + delta (both windows cut at the
//                ends of the clip), and n > previous onset + wait. Durations in seconds become
//                frames as floor(seconds * sr / hop), and the post windows get one frame more:
//                at 16 kHz and hop 512 that is pre_max 0, post_max 1, pre_avg 3, post_avg 4,
//                wait 0. So at this rate the max window is the frame itself and `wait` is
//                nothing: one sharp event can fire on two neighbouring frames, as librosa's
//                does.
//   times        onset frame n is at n * hop / sr seconds.
//
// So events are reported late: a click in silence at the first frame centre after it (at the
// second when it falls less than a millisecond before a centre: 0 to 33 ms late), often at
// the following frame too; in noise the first may be lost. Allow two hops (64 ms).
#include <span>
#include <vector>

namespace vkg::audio {

struct OnsetOptions {
  int hop = 512;   // samples at 16 kHz (32 ms)
  int fft = 2048;  // window and DFT length (128 ms)
  int mels = 128;
  // Peak picking, in seconds; see above for how they become frames.
  double pre_max = 0.03;
  double post_max = 0.00;
  double pre_avg = 0.10;
  double post_avg = 0.10;
  double wait = 0.03;
  double delta = 0.07;  // on the envelope normalised to [0, 1]
};

// The onset strength envelope before normalising (the mean rise per band, in dB), one value
// per frame: samples.size() / hop + 1 values, or none for an empty clip. Throws
// std::invalid_argument for non-finite samples or options out of range.
std::vector<double> onset_strength(std::span<const float> samples_16k,
                                   const OnsetOptions& options = {});

// Onset times in seconds, increasing. A clip shorter than 3 hops (96 ms), whose envelope is
// all padding, or one whose envelope is flat, has none. Throws as onset_strength does.
std::vector<double> waveform_onsets(std::span<const float> samples_16k,
                                    const OnsetOptions& options = {});

}  // namespace vkg::audio
