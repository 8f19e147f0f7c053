// `vkgesture speak` as a user runs it, on a tiny model trained here through the command
// line: the video of a text is exactly as long as the speech espeak-ng made for it (frames
// from the audio clock, streams checked with ffprobe), a given WAV gives its own frame count
// and the generated motion, and bad inputs get one clear error.
#include <gtest/gtest.h>

#include "audio/clock.h"
#include "audio/decode.h"
#include "body/motion.h"
#include "tests/speak/command.h"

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
  };
  for (const Case& c : cases) {
    const test::Result r = shell(speak(c.weights) + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir() / "a.mp4")) << c.args;
  }
}

}  // namespace
}  // namespace vkg
