// `vkgesture speak` as a user runs it, on a tiny model trained here through the command
// line: the video of a text is exactly as long as the speech espeak-ng made for it (frames
// from the audio clock, streams checked with ffprobe), a given WAV gives its own frame count
// and the generated motion, a speech of several windows streams (its first frame is encoding
// before the last window is generated; with a framing camera it is not) and saves the motion
// `generate` makes, the motion handed out window by window is the one decoded whole, weights
// that overflow stop the stream with generate's error and leave no video, and bad inputs get
// one clear error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "audio/clock.h"
#include "audio/decode.h"
#include "audio/features.h"
#include "audio/write_wav.h"
#include "body/motion.h"
#include "gesture/gesture_model.h"
#include "io/safetensors.h"
#include "speaker/motion_vector.h"
#include "tests/common/test_device.h"
#include "tests/pipeline/command.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;
using test::shell;
using test::vkgesture;

const fs::path& dir() {
  return test::scratch("vkg_speak_cmd");
}

class SpeakCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const test::Result r =
        shell("cd " + dir().string() + " && " + vkgesture() +
              " make-speaker --out speaker --minutes 0.3 --seed 4 && " + vkgesture() +
              " train --data speaker --out w.safetensors --batch 2 --width 16 "
              "--steps 2 --validate-every 2");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  static std::string speak(const std::string& weights = "w.safetensors") {
    return "cd " + dir().string() + " && " + vkgesture() + " speak --weights " + weights + " ";
  }
};

TEST_F(SpeakCommand, TextMakesAVideoAsLongAsItsSpeech) {
  const test::Result r = shell(speak() +
                               "--text 'Good morning. Today we talk about the weather.' "
                               "--out text.mp4 --save-speech text.wav --size 128x128 --msaa 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const audio::Audio speech = audio::decode(dir() / "text.wav");
  ASSERT_GT(speech.duration(), 1.0) << "espeak-ng said less than a second";
  const int64_t frames =
      audio::Clock(30, speech.sample_rate, int64_t(speech.samples.size())).frames();
  const auto streams = test::probe_streams(dir() / "text.mp4");
  ASSERT_EQ(streams.size(), 2u) << r.output;
  const test::Stream* video = test::find_stream(streams, "h264");
  const test::Stream* sound = test::find_stream(streams, "aac");
  ASSERT_TRUE(video && sound);
  EXPECT_EQ(video->frames, frames);
  EXPECT_EQ(video->width, 128);
  EXPECT_NEAR(video->duration, speech.duration(), 1.0 / 30);
  EXPECT_NEAR(sound->duration, speech.duration(), 0.05);
  // Marked as generated in the file's tags as well as in the picture.
  const test::Result tags =
      shell("ffprobe -v error -show_entries format_tags=comment -of csv=p=0 " +
            (dir() / "text.mp4").string());
  EXPECT_NE(tags.output.find("generated"), std::string::npos) << tags.output;
  EXPECT_FALSE(fs::exists(dir() / "speech.wav")) << "the scratch speech stays out of the folder";
}

TEST_F(SpeakCommand, AudioGivesItsFrameCountAndTheMotion) {
  const fs::path wav = dir() / "speaker" / "clip_000.wav";
  const test::Result r = shell(speak() + "--audio " + wav.string() +
                               " --out clip.mp4 --save-motion clip.npz --size 96x64 --msaa 1 "
                               "--fps 15 --camera framing --no-mark");
  ASSERT_EQ(r.status, 0) << r.output;
  const audio::Audio speech = audio::decode(wav);
  const int64_t n = int64_t(speech.samples.size());
  const body::Motion motion = body::read_motion(dir() / "clip.npz", 10, 10);
  EXPECT_EQ(motion.frames, audio::Clock(30, speech.sample_rate, n).frames());
  const auto streams = test::probe_streams(dir() / "clip.mp4");
  const test::Stream* video = test::find_stream(streams, "h264");
  ASSERT_TRUE(video) << r.output;
  EXPECT_EQ(video->frames, audio::Clock(15, speech.sample_rate, n).frames());
  EXPECT_EQ(video->height, 64);
}

// The speaker's clips one after another, at least `seconds` long.
fs::path long_speech(double seconds) {
  const fs::path out = dir() / "long.wav";
  if (fs::exists(out)) return out;
  std::vector<fs::path> clips;
  for (const auto& entry : fs::directory_iterator(dir() / "speaker"))
    if (entry.path().extension() == ".wav") clips.push_back(entry.path());
  std::sort(clips.begin(), clips.end());
  std::vector<float> samples;
  int rate = 1;
  for (size_t k = 0; !clips.empty() && samples.size() < size_t(seconds * rate); ++k) {
    const audio::Audio a = audio::decode(clips[k % clips.size()]);
    rate = a.sample_rate;
    samples.insert(samples.end(), a.samples.begin(), a.samples.end());
  }
  audio::write_wav(out, samples, rate);
  return out;
}

// speak's "(K of N windows generated)" at the first frame.
std::pair<int, int> windows_at_first_frame(const std::string& output) {
  const size_t at = output.find(" windows generated)");
  const size_t open = output.rfind('(', at);
  int k = -1, n = -1;
  if (at != std::string::npos && open != std::string::npos)
    std::sscanf(output.c_str() + open, "(%d of %d", &k, &n);
  return {k, n};
}

TEST_F(SpeakCommand, ALongSpeechStreamsAndSavesTheMotionGenerateMakes) {
  const fs::path wav = long_speech(25);  // 750 frames: 6 windows
  const test::Result r =
      shell(speak() + "--audio " + wav.string() +
            " --out long.mp4 --save-motion long.npz --size 64x64 --msaa 1 && " + vkgesture() +
            " generate --weights w.safetensors --audio " + wav.string() + " --out generated.npz");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto [first, windows] = windows_at_first_frame(r.output);
  EXPECT_GE(windows, 6) << r.output;
  EXPECT_GE(first, 1) << r.output;
  EXPECT_LT(first, windows) << "the first frame waited for the whole generation\n" << r.output;
  const body::Motion saved = body::read_motion(dir() / "long.npz", 10, 10);
  const body::Motion generated = body::read_motion(dir() / "generated.npz", 10, 10);
  EXPECT_EQ(saved.frames, generated.frames);
  EXPECT_TRUE(saved.poses == generated.poses);
  EXPECT_TRUE(saved.translation == generated.translation);
  EXPECT_TRUE(saved.expressions == generated.expressions);
  const audio::Audio speech = audio::decode(wav);
  const auto streams = test::probe_streams(dir() / "long.mp4");
  const test::Stream* video = test::find_stream(streams, "h264");
  ASSERT_TRUE(video) << r.output;
  EXPECT_EQ(video->frames,
            audio::Clock(30, speech.sample_rate, int64_t(speech.samples.size())).frames());
}

TEST_F(SpeakCommand, AFramingCameraWaitsForTheWholeMotion) {
  const fs::path wav = long_speech(25);
  const test::Result r = shell(speak() + "--audio " + wav.string() +
                               " --out framed.mp4 --size 64x64 --msaa 1 --camera framing");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto [first, windows] = windows_at_first_frame(r.output);
  EXPECT_GE(windows, 6) << r.output;
  EXPECT_EQ(first, windows) << r.output;
}

TEST_F(SpeakCommand, TheMotionHandedOutWindowByWindowIsTheOneDecodedWhole) {
  gesture::GestureModel model(testing_support::device(), dir() / "w.safetensors");
  const audio::FeatureTrack track = audio::speech_features(long_speech(25), {});
  const std::vector<float> pose = model.initial_pose(0);
  const body::Motion whole =
      speaker::decode_normalised(model.speaker(), model.generate_normalised(track, pose).values);
  gesture::MotionStream stream = model.stream(track, pose);
  std::vector<int> lengths;
  while (stream.next()) lengths.push_back(stream.motion().frames);
  ASSERT_EQ(lengths.size(), stream.windows());
  EXPECT_LT(lengths.front(), whole.frames);
  EXPECT_TRUE(std::is_sorted(lengths.begin(), lengths.end()));
  const body::Motion streamed = stream.take();
  EXPECT_EQ(streamed.frames, whole.frames);
  EXPECT_EQ(streamed.frame_rate, whole.frame_rate);
  EXPECT_EQ(streamed.betas, whole.betas);
  EXPECT_TRUE(streamed.poses == whole.poses);
  EXPECT_TRUE(streamed.translation == whole.translation);
  EXPECT_TRUE(streamed.expressions == whole.expressions);
  EXPECT_TRUE(model.generate(track, pose).poses == whole.poses);
}

TEST_F(SpeakCommand, WeightsThatOverflowStopTheStreamWithTheGenerationError) {
  // Every generator weight at 1e30: finite in the file, infinite or NaN after a layer or two.
  io::SafeTensors file = io::read_safetensors(dir() / "w.safetensors");
  int scaled = 0;
  for (io::SafeTensor& t : file.tensors)
    if (t.dtype == "F32" && t.name.find("weight") != std::string::npos) {
      std::vector<float> huge(t.size(), 1e30f);
      t.data.assign(reinterpret_cast<const char*>(huge.data()), huge.size() * sizeof(float));
      ++scaled;
    }
  ASSERT_GT(scaled, 0);
  io::write_safetensors(dir() / "overflow.safetensors", file);
  const std::string wav = (dir() / "speaker" / "clip_000.wav").string();
  const test::Result streamed =
      shell(speak("overflow.safetensors") + "--audio " + wav + " --out overflow.mp4 --size 64x64");
  const test::Result whole =
      shell("cd " + dir().string() + " && " + vkgesture() +
            " generate --weights overflow.safetensors --audio " + wav + " --out overflow.npz");
  EXPECT_EQ(streamed.status, 2) << streamed.output;
  EXPECT_EQ(whole.status, 2) << whole.output;
  const std::string error = "overflow.safetensors: generated parameters (the weights overflow)";
  EXPECT_NE(streamed.output.find(error), std::string::npos) << streamed.output;
  // The same element named as when the whole motion is checked at once.
  const size_t at = whole.output.find(error);
  ASSERT_NE(at, std::string::npos) << whole.output;
  const std::string line = whole.output.substr(at, whole.output.find('\n', at) - at);
  EXPECT_NE(streamed.output.find(line), std::string::npos) << streamed.output << "\n" << line;
  EXPECT_FALSE(fs::exists(dir() / "overflow.mp4"));
}

// The speech of --text goes to a private folder: a fixed /tmp/vkgesture-speak-<pid>, reused
// when it exists and followed when it is a symbolic link, would let anyone choose where the
// speech is written.
TEST_F(SpeakCommand, TheScratchFolderIsPrivate) {
  const fs::path tmp = dir() / "tmp_private", planted = dir() / "planted";
  fs::create_directories(tmp);
  fs::create_directories(planted);
  // exec keeps the shell's process number, so $$ is the number vkgesture runs as.
  const test::Result r =
      shell("cd " + dir().string() + " && TMPDIR=" + tmp.string() + " sh -c 'ln -s " +
            planted.string() + " \"$TMPDIR/vkgesture-speak-$$\" && exec " + vkgesture() +
            " speak --weights w.safetensors --text hello --out private.mp4 "
            "--size 64x64 --msaa 1'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_empty(planted)) << "speak wrote through a planted link";
  // Nothing else is left in the temporary folder.
  size_t left = 0;
  for (const auto& entry : fs::directory_iterator(tmp)) left += !fs::is_symlink(entry.path());
  EXPECT_EQ(left, 0u);
}

// SIGTERM while the video encodes: no scratch folder, partial video or ffmpeg log is left.
TEST_F(SpeakCommand, ASignalLeavesNothingBehind) {
  const fs::path tmp = dir() / "tmp_signal", out = dir() / "signal";
  fs::create_directories(tmp);
  fs::create_directories(out);
  std::string text;
  for (int i = 0; i < 20; ++i) text += "This sentence is here to make the speech long. ";
  const test::Result r = shell(
      "cd " + out.string() + " && (TMPDIR=" + tmp.string() + " " + vkgesture() +
      " speak --weights ../w.safetensors --text '" + text +
      "' --out v.mp4 --size 256x256 --msaa 1 > log.txt 2>&1 & pid=$!; "
      "for i in $(seq 1200); do ls -a | grep -q '^[.]v[.]mp4[.]tmp' && break; sleep 0.05; done; "
      "kill -TERM $pid; wait $pid; echo status $?)");
  EXPECT_NE(r.output.find("status 143"), std::string::npos) << r.output;
  std::vector<std::string> left;
  for (const fs::path& folder : {tmp, out})
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.path().filename() != "log.txt") left.push_back(entry.path().string());
  EXPECT_TRUE(left.empty()) << left.front();
}

// --save-speech must not appear when the video fails.
TEST_F(SpeakCommand, TheSpeechIsKeptOnlyWithTheVideo) {
  const test::Result r =
      shell("cd " + dir().string() + " && VKG_FFMPEG=/nonexistent/ffmpeg " + vkgesture() +
            " speak --weights w.safetensors --text hello --out failed.mp4 "
            "--save-speech failed.wav --size 64x64 --msaa 1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_FALSE(fs::exists(dir() / "failed.wav"));
  EXPECT_FALSE(fs::exists(dir() / "failed.mp4"));
}

TEST_F(SpeakCommand, WithoutEspeakNamesThePackage) {
  // The binary is run by its full path; with no espeak-ng on PATH the text cannot be spoken.
  const test::Result r = shell("cd " + dir().string() + " && env PATH=/nonexistent " + vkgesture() +
                               " speak --weights w.safetensors --text 'hello' --out none.mp4");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("espeak-ng"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("apt-get install espeak-ng"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir() / "none.mp4"));
}

TEST_F(SpeakCommand, BadInputsGetOneClearError) {
  struct Case {
    std::string args, expected, weights = "w.safetensors";
  };
  const std::vector<Case> cases = {
      {"--text hi --out a.mp4", "missing.safetensors: no such checkpoint", "missing.safetensors"},
      {"--out a.mp4", "exactly one of --audio"},
      {"--text hi --audio speaker/clip_000.wav --out a.mp4", "exactly one of --audio"},
      {"--text '  ' --out a.mp4", "blank"},
      {"--audio nothing.wav --out a.mp4", "nothing.wav"},
      {"--text hi --out a.mp4 --size 12by12", "--size"},
      {"--text hi --out a.mp4 --camera sideways", "sideways"},
      {"--audio speaker/clip_000.wav --out speaker/clip_000.wav", "is also an input"},
      {"--text hi --out no/such/folder/a.mp4", "folder"},
      {"--text 'a secret text' --voice nosuch --out a.mp4", "--voice nosuch: espeak-ng failed"},
      {"--audio speaker/clip_000.wav --fps nan --out a.mp4", "--fps: value nan is not a finite"},
  };
  for (const Case& c : cases) {
    const test::Result r = shell(speak(c.weights) + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir() / "a.mp4")) << c.args;
    EXPECT_EQ(r.output.find("secret"), std::string::npos) << "the text was echoed: " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
}

}  // namespace
}  // namespace vkg
