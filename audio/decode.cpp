#include "audio/decode.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "io/error.h"
#include "io/input_file.h"

namespace vkg::audio {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

uint32_t le32(const char* p) {
  auto b = [p](int i) { return static_cast<uint32_t>(static_cast<unsigned char>(p[i])); };
  return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

// libsndfile quietly shortens a WAV whose data chunk runs past the end of the file (it only
// notes it in its log), which would turn a cut-off download into a shorter clip without a
// word. The chunk walk below finds the declared data size and compares it with the file.
void check_wav_length(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[12];
  if (!in.read(header, sizeof header) || std::string(header, 4) != "RIFF") return;
  const uint64_t file_size = std::filesystem::file_size(path);
  uint64_t at = sizeof header;
  char chunk[8];
  while (at + sizeof chunk <= file_size && in.seekg(static_cast<std::streamoff>(at)) &&
         in.read(chunk, sizeof chunk)) {
    uint32_t size = le32(chunk + 4);
    at += sizeof chunk;
    if (std::string(chunk, 4) == "data") {
      // Streaming writers leave 0 or 0xFFFFFFFF there because they cannot seek back.
      bool placeholder = size == 0 || size == 0xFFFFFFFFu;
      if (!placeholder && at + size > file_size)
        fail(path, "truncated: the header declares " + std::to_string(size) +
                       " bytes of audio but the file holds " + std::to_string(file_size - at));
      return;
    }
    at += size + (size & 1);
  }
}

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};

using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

SndfilePtr open_audio(const std::filesystem::path& path, SF_INFO& info) {
  {
    io::InputFile regular(path);  // refuses FIFOs, devices and folders before libsndfile
    if (regular.size() == 0) fail(path, "the file is empty (0 bytes)");
  }
  SndfilePtr file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) fail(path, std::string("not a readable audio file (") + sf_strerror(nullptr) + ")");
  if (info.channels < 1 || info.samplerate < 1)
    fail(path, "invalid channel count or sample rate in the header");
  return file;
}

}  // namespace

AudioInfo probe(const std::filesystem::path& path) {
  SF_INFO info{};
  SndfilePtr file = open_audio(path, info);
  AudioInfo out;
  out.sample_rate = info.samplerate;
  out.channels = info.channels;
  if (info.frames >= 0 && info.frames < SF_COUNT_MAX) out.frames = info.frames;
  return out;
}

Audio decode(const std::filesystem::path& path, int64_t max_samples) {
  SF_INFO info{};
  SndfilePtr file = open_audio(path, info);
  int major = info.format & SF_FORMAT_TYPEMASK;
  if (major == SF_FORMAT_WAV || major == SF_FORMAT_WAVEX) check_wav_length(path);

  Audio audio;
  audio.sample_rate = info.samplerate;
  audio.channels = info.channels;
  if (info.frames > max_samples && info.frames < SF_COUNT_MAX)
    fail(path, "the header declares " + std::to_string(info.frames) + " samples, more than the " +
                   std::to_string(max_samples) + " this reader takes");
  // What the header claims is only a hint: the reservation stays modest and the samples
  // grow as they are actually decoded.
  constexpr sf_count_t kReserveLimit = sf_count_t{1} << 22;
  if (info.frames > 0)
    audio.samples.reserve(static_cast<size_t>(std::min(info.frames, kReserveLimit)));
  // About 4 MB of interleaved samples per read, whatever the channel count.
  const sf_count_t block = std::max<sf_count_t>(1, (sf_count_t{1} << 20) / info.channels);
  std::vector<float> interleaved(static_cast<size_t>(block * info.channels));
  const float scale = 1.0f / static_cast<float>(info.channels);
  sf_count_t got;
  while ((got = sf_readf_float(file.get(), interleaved.data(), block)) > 0) {
    if (static_cast<int64_t>(audio.samples.size()) + got > max_samples)
      fail(path,
           "holds more than the " + std::to_string(max_samples) + " samples this reader takes");
    for (sf_count_t i = 0; i < got; ++i) {
      const float* frame = interleaved.data() + i * info.channels;
      float sum = 0;
      for (int c = 0; c < info.channels; ++c) sum += frame[c];
      audio.samples.push_back(sum * scale);
    }
  }
  if (sf_error(file.get()) != SF_ERR_NO_ERROR)
    fail(path, std::string("decoding failed: ") + sf_strerror(file.get()));
  // Compressed formats state their length up front; a shortfall means the file was cut off.
  auto read = static_cast<sf_count_t>(audio.samples.size());
  if (info.frames > read && info.frames < SF_COUNT_MAX)
    fail(path, "truncated: the header declares " + std::to_string(info.frames) +
                   " samples but only " + std::to_string(read) + " could be decoded");
  if (audio.samples.empty()) fail(path, "the file holds no audio samples");
  for (size_t i = 0; i < audio.samples.size(); ++i) {
    if (!std::isfinite(audio.samples[i]))
      fail(path, "non-finite sample at index " + std::to_string(i));
    if (std::fabs(audio.samples[i]) > kMaxSampleMagnitude)
      fail(path, "sample " + std::to_string(i) + " is " + std::to_string(audio.samples[i]) +
                     ", beyond " + std::to_string(int(kMaxSampleMagnitude)) +
                     " times full scale (a broken float file?)");
  }
  return audio;
}

bool is_silent(const Audio& audio) {
  const float threshold = 1e-4f;
  for (float s : audio.samples)
    if (std::fabs(s) >= threshold) return false;
  return true;
}

void require_speech_sample_rate(const std::filesystem::path& path) {
  const int rate = probe(path).sample_rate;
  if (rate < kMinSpeechSampleRate || rate > kMaxSpeechSampleRate)
    throw InputError(path.string() + ": sample rate " + std::to_string(rate) +
                     " Hz; speech needs " + std::to_string(kMinSpeechSampleRate) + " to " +
                     std::to_string(kMaxSpeechSampleRate) + " Hz");
}

}  // namespace vkg::audio
