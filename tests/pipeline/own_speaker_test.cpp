// Bring your own speaker, as docs/cli.md "Bring your own speaker" walks through it, through the
// command line only: a folder of OpenPose JSON per video and its speech in, `fit` per video,
// `train` on the fitted motion, `speak` a WAV: a video out. The "videos" here are a tiny synthetic
// speaker turned into keypoints, so the test needs nothing outside the repository.
#include <gtest/gtest.h>

#include <algorithm>

#include "audio/clock.h"
#include "audio/decode.h"
#include "tests/pipeline/command.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;

TEST(OwnSpeaker, KeypointsAndSpeechInVideoOut) {
  const fs::path dir = test::scratch("vkg_own_speaker");
  const std::string vk = test::vkgesture();
  auto step = [&](const std::string& command) {
    const test::Result r = test::shell("cd " + dir.string() + " && " + command);
    EXPECT_EQ(r.status, 0) << command << "\n" << r.output;
    return r.status == 0;
  };
  // Stand-ins for the user's material: two videos' keypoints (video_a/, video_b/) and speech.
  ASSERT_TRUE(step(vk + " make-model --out body.npz"));
  ASSERT_TRUE(step(vk + " make-speaker --out truth --minutes 0.25 --seed 9 --model body.npz"));
  std::vector<std::string> videos;
  for (const auto& e : fs::directory_iterator(dir / "truth"))
    if (e.path().extension() == ".npz") videos.push_back(e.path().stem().string());
  std::sort(videos.begin(), videos.end());
  ASSERT_GE(videos.size(), 2u);
  fs::create_directories(dir / "mine");
  for (const std::string& v : videos) {
    ASSERT_TRUE(step(vk + " make-keypoints --model body.npz --motion truth/" + v +
                     ".npz --out openpose/" + v + " --noise-px 2 --dropout 0.05 --glitch 0.02"));
    fs::copy_file(dir / "truth" / (v + ".wav"), dir / "mine" / (v + ".wav"));
  }

  // The steps of docs/cli.md: fit each video, train, speak.
  for (const std::string& v : videos)
    ASSERT_TRUE(step(vk + " fit --model body.npz --keypoints openpose/" + v + " --out mine/" + v +
                     ".npz --report mine/" + v + ".fit.csv"));
  ASSERT_TRUE(step(vk + " train --data mine --model body.npz --out me.safetensors --steps 2 "
                        "--batch 2 --width 16 --validate-every 2"));
  const fs::path speech = dir / "truth" / (videos[0] + ".wav");
  ASSERT_TRUE(step(vk + " speak --weights me.safetensors --model body.npz --audio " +
                   speech.string() + " --out me.mp4 --size 128x128 --msaa 1"));

  const audio::Audio a = audio::decode(speech);
  const auto streams = test::probe_streams(dir / "me.mp4");
  const test::Stream* video = test::find_stream(streams, "h264");
  ASSERT_TRUE(video);
  EXPECT_TRUE(test::find_stream(streams, "aac"));
  EXPECT_EQ(video->frames, audio::Clock(30, a.sample_rate, int64_t(a.samples.size())).frames());
}

}  // namespace
}  // namespace vkg
