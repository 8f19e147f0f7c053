// `vkgesture render` end to end, as a user runs it: the MP4 checked with ffprobe (one H.264
// stream of the size and frame count, one AAC stream as long as the speech, the synthetic-
// content tag) and decoded (the mark in its corner), PNG sequences and conditioning maps,
// and the failures: no ffmpeg, ffmpeg dying mid-stream, bad options.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>

#include "body/motion.h"
#include "io/input_file.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("vkg_render_cmd_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

struct Result {
  int status;
  std::string output;
};

Result shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A body model, a 45-frame motion with zero orientation and translation (the body at the
// camera's origin: only the framing camera sees it) and 1.37 s of speech-like audio.
struct Inputs {
  fs::path model = scratch() / "body.npz", motion = scratch() / "motion.npz",
           audio = scratch() / "speech.wav";
  Inputs() {
    if (fs::exists(audio)) return;
    EXPECT_EQ(shell(std::string(VKGESTURE_BINARY) + " make-model --out " + model.string()).status,
              0);
    body::Motion m;
    m.frames = 45;
    m.poses.assign(size_t(m.frames) * 165, 0.0);
    for (int t = 0; t < m.frames; ++t) m.poses[size_t(t) * 165 + 3 * 16 + 2] = -0.02 * t;
    m.translation.assign(size_t(m.frames) * 3, 0.0);
    m.betas.assign(10, 0.0);
    m.expressions.assign(size_t(m.frames) * 10, 0.0);
    body::write_motion(motion, m);
    EXPECT_EQ(shell("ffmpeg -v error -y -f lavfi -i sine=frequency=220:duration=1.37 -ar 16000 " +
                    audio.string())
                  .status,
              0);
  }
  std::string args() const {
    return std::string(VKGESTURE_BINARY) + " render --model " + model.string() + " --motion " +
           motion.string();
  }
};

const Inputs& inputs() {
  static Inputs in;
  return in;
}

std::string probe(const fs::path& video) {
  return shell(
             "ffprobe -v error -show_entries "
             "stream=codec_type,codec_name,width,height,nb_frames,duration,pix_fmt,color_range,"
             "color_space,color_transfer,color_primaries "
             "-show_entries format_tags=comment,description -of default=nw=1 " +
             video.string())
      .output;
}

// The first decoded frame as RGB bytes.
std::string first_frame(const fs::path& video) {
  return shell("ffmpeg -v error -i " + video.string() + " -frames:v 1 -f rawvideo -pix_fmt rgb24 -")
      .output;
}

// Counts of dark and bright pixels in the bottom-right corner (a quarter wide, a tenth high).
std::pair<int, int> corner_tones(const std::string& rgb, int w, int h) {
  int dark = 0, bright = 0;
  for (int y = h - h / 10; y < h; ++y)
    for (int x = w - w / 4; x < w; ++x) {
      const auto* p = reinterpret_cast<const uint8_t*>(&rgb[(size_t(y) * w + x) * 3]);
      int grey = (p[0] + p[1] + p[2]) / 3;
      dark += grey < 90;
      bright += grey > 200;
    }
  return {dark, bright};
}

std::string value_of(const std::string& text, const std::string& key, int occurrence = 0) {
  size_t at = 0;
  for (int i = 0; i <= occurrence; ++i) {
    at = text.find(key + "=", at);
    if (at == std::string::npos) return {};
    at += key.size() + 1;
  }
  return text.substr(at, text.find('\n', at) - at);
}

TEST(RenderCommand, Mp4HasOneH264AndOneAacStreamTheTagAndTheMark) {
  const Inputs& in = inputs();
  fs::path out = scratch() / "speech.mp4";
  Result r = shell(in.args() + " --audio " + in.audio.string() +
                   " --camera framing --size 256x192 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::string info = probe(out);
  EXPECT_EQ(value_of(info, "codec_name", 0), "h264") << info;
  EXPECT_EQ(value_of(info, "codec_type", 0), "video");
  EXPECT_EQ(value_of(info, "width"), "256");
  EXPECT_EQ(value_of(info, "height"), "192");
  EXPECT_EQ(value_of(info, "pix_fmt"), "yuv420p");
  EXPECT_EQ(value_of(info, "nb_frames", 0), "41");  // round(1.37 s x 30): the audio is the clock
  EXPECT_EQ(value_of(info, "codec_name", 1), "aac");
  EXPECT_EQ(value_of(info, "codec_type", 1), "audio");
  EXPECT_NEAR(std::stod(value_of(info, "duration", 1)), 1.37, 1.0 / 30);
  EXPECT_EQ(info.find("codec_type", info.find("codec_type=audio") + 1), std::string::npos)
      << "exactly two streams";
  for (const char* tag : {"TAG:comment", "TAG:description"}) {
    std::string text = value_of(info, tag);
    EXPECT_NE(text.find("vkgesture"), std::string::npos) << tag << ": " << info;
    EXPECT_NE(text.find("synthetic"), std::string::npos) << tag;
  }
  {
    // +faststart: the index (moov) precedes the media data (mdat).
    std::ifstream f(out, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    size_t moov = bytes.find("moov"), mdat = bytes.find("mdat");
    ASSERT_NE(moov, std::string::npos);
    ASSERT_NE(mdat, std::string::npos);
    EXPECT_LT(moov, mdat);
  }
  auto [dark, bright] = corner_tones(first_frame(out), 256, 192);
  EXPECT_GT(dark, 50);    // the mark's box
  EXPECT_GT(bright, 20);  // its letters (and the white background around)

  fs::path unmarked = scratch() / "unmarked.mp4";
  ASSERT_EQ(
      shell(in.args() + " --camera framing --size 256x192 --no-mark --out " + unmarked.string())
          .status,
      0);
  auto [dark2, bright2] = corner_tones(first_frame(unmarked), 256, 192);
  EXPECT_EQ(dark2, 0);  // plain background where the mark was
  EXPECT_GT(bright2, 1000);
  EXPECT_EQ(value_of(probe(unmarked), "nb_frames", 0), "45");  // no audio: the motion's length
}

// Width and height from a PNG's IHDR chunk.
std::pair<uint32_t, uint32_t> png_size(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char b[24] = {};
  f.read(reinterpret_cast<char*>(b), 24);
  auto be = [&](int at) {
    return uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 | uint32_t(b[at + 2]) << 8 | b[at + 3];
  };
  EXPECT_EQ(b[1], 'P');
  return {be(16), be(20)};
}

TEST(RenderCommand, FolderOutputWritesPngSequencesAndConditioningMaps) {
  const Inputs& in = inputs();
  for (std::string pass : {"shaded", "normal", "depth", "parts"}) {
    fs::path dir = scratch() / ("png_" + pass);
    Result r = shell(in.args() + " --camera framing --size 96x128 --fps 10 --pass " + pass +
                     " --out " + dir.string() + "/");
    ASSERT_EQ(r.status, 0) << r.output;
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      ++files;
      EXPECT_EQ(png_size(e.path()), (std::pair<uint32_t, uint32_t>{96, 128})) << e.path();
    }
    EXPECT_EQ(files, 15) << pass;  // 45 frames at 30 fps shown at 10 fps
    std::string first = (pass == "shaded" ? "frame" : pass) + "_000000.png";
    EXPECT_TRUE(fs::exists(dir / first)) << first;
  }
}

// The RGB of pixel (x, y) of the first frame of a picture or video, decoded by ffmpeg.
std::array<int, 3> pixel(const fs::path& file, int w, int x, int y) {
  std::string rgb = first_frame(file);
  size_t at = (size_t(y) * w + x) * 3;
  if (rgb.size() < at + 3) return {-1, -1, -1};
  return {uint8_t(rgb[at]), uint8_t(rgb[at + 1]), uint8_t(rgb[at + 2])};
}

bool near(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(a[k] - b[k]) > 40) return false;
  return true;
}

TEST(RenderCommand, BackgroundImageOrVideoShowsWhereTheBodyIsNot) {
  const Inputs& in = inputs();
  fs::path image = scratch() / "red.png", video = scratch() / "blue.mp4";
  ASSERT_EQ(
      shell("ffmpeg -v error -y -f lavfi -i color=c=red:s=32x32 -frames:v 1 " + image.string())
          .status,
      0);
  ASSERT_EQ(shell("ffmpeg -v error -y -f lavfi -i color=c=blue:s=80x60:d=1 -pix_fmt yuv420p " +
                  video.string())
                .status,
            0);
  for (auto [background, colour] : {std::pair{image, std::array<int, 3>{255, 0, 0}},
                                    std::pair{video, std::array<int, 3>{0, 0, 255}}}) {
    fs::path dir = scratch() / ("bg_" + background.stem().string());
    Result r = shell(in.args() + " --camera framing --size 64x48 --no-mark --background " +
                     background.string() + " --out " + dir.string() + "/");
    ASSERT_EQ(r.status, 0) << r.output;
    fs::path first = dir / "frame_000000.png";
    EXPECT_TRUE(near(pixel(first, 64, 1, 1), colour)) << background;
    EXPECT_FALSE(near(pixel(first, 64, 32, 24), colour)) << "the body covers the centre";
  }
  Result r = shell(in.args() + " --background " + (scratch() / "none.mp4").string() + " --out " +
                   (scratch() / "x").string() + "/");
  EXPECT_EQ(r.status, 2) << r.output;
  fs::path garbage = scratch() / "garbage.png";
  std::ofstream(garbage) << "\x89PNG truncated";
  r = shell(in.args() + " --background " + garbage.string() + " --out " +
            (scratch() / "x").string() + "/");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("garbage.png"), std::string::npos) << r.output;
}

// A plain video's frames go to the encoder converted to yuv420p on the GPU; a composited one
// (here over a white picture, the clear colour itself, so the frames are the same) as RGBA,
// converted by ffmpeg's swscale. Both must carry the same colour tags and decode to the same
// colours: no shift of range or matrix, differences only where chroma is subsampled
// differently at edges.
TEST(RenderCommand, GpuConvertedFramesDecodeToTheColoursOfTheRgbaPath) {
  const Inputs& in = inputs();
  fs::path white = scratch() / "white.png", direct = scratch() / "direct.mp4",
           composited = scratch() / "composited.mp4";
  ASSERT_EQ(
      shell("ffmpeg -v error -y -f lavfi -i color=c=white:s=256x192 -frames:v 1 " + white.string())
          .status,
      0);
  for (const fs::path& out : {direct, composited}) {
    std::string extra = out == composited ? " --background " + white.string() : "";
    Result r = shell(in.args() + " --camera framing --size 256x192 --out " + out.string() + extra);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  std::string a = probe(direct), b = probe(composited);
  for (const char* key :
       {"pix_fmt", "color_range", "color_space", "color_transfer", "color_primaries", "nb_frames"})
    EXPECT_EQ(value_of(a, key), value_of(b, key)) << key;
  std::string ra = first_frame(direct), rb = first_frame(composited);
  ASSERT_EQ(ra.size(), size_t(256) * 192 * 3);
  ASSERT_EQ(rb.size(), ra.size());
  double sum = 0;
  size_t far = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    int d = std::abs(int(uint8_t(ra[i])) - int(uint8_t(rb[i])));
    sum += d;
    far += d > 8;
  }
  EXPECT_LT(sum / double(ra.size()), 1.0);
  EXPECT_LT(double(far), 0.01 * double(ra.size()));
  EXPECT_EQ(pixel(direct, 256, 1, 1), (std::array<int, 3>{255, 255, 255}));  // the background
}

// A width that is not whole 8-pixel blocks goes to the encoder as RGBA, marked as well.
TEST(RenderCommand, WidthsTheGpuDoesNotConvertStillMakeAMarkedVideo) {
  const Inputs& in = inputs();
  fs::path out = scratch() / "odd_blocks.mp4";
  Result r = shell(in.args() + " --camera framing --size 260x192 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::string info = probe(out);
  EXPECT_EQ(value_of(info, "width"), "260");
  EXPECT_EQ(value_of(info, "nb_frames", 0), "45");
  auto [dark, bright] = corner_tones(first_frame(out), 260, 192);
  EXPECT_GT(dark, 50);
  EXPECT_GT(bright, 20);
}

TEST(SheetCommands, WritePngsOfTheRequestedSizeAndRejectBadOptions) {
  const Inputs& in = inputs();
  std::string common = " --model " + in.model.string() + " --motion " + in.motion.string();
  std::string binary = VKGESTURE_BINARY;
  fs::path sheet = scratch() / "sheet.png", trace = scratch() / "trace.png";
  Result r = shell(binary + " contact-sheet" + common + " --count 6 --columns 3 --cell 64 --out " +
                   sheet.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto [width, height] = png_size(sheet);  // 2 rows of 64 and the mark's band under them
  EXPECT_EQ(width, 192u);
  EXPECT_GT(height, 128u + 10);
  EXPECT_LT(height, 128u + 40);
  r = shell(binary + " trace" + common + " --size 200 --out " + trace.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(png_size(trace), (std::pair<uint32_t, uint32_t>{200, 200}));
  for (std::string bad : {" trace --keyframe 45", " contact-sheet --camera sideways"}) {
    fs::path out = scratch() / "bad_sheet.png";
    r = shell(binary + bad + common + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(RenderCommand, OverlayDrawsOpenPoseKeypoints) {
  const Inputs& in = inputs();
  fs::path keypoints = scratch() / "keypoints";
  fs::create_directories(keypoints);
  for (int t = 0; t < 3; ++t) {
    // Neck (1) to mid hip (8) down the left edge, where the body is not.
    std::ostringstream body;
    for (int i = 0; i < 25; ++i) {
      bool on = i == 1 || i == 8;
      body << (i ? "," : "") << (on ? 4 : 0) << ","
           << (i == 1   ? 6
               : i == 8 ? 40
                        : 0)
           << "," << (on ? 0.9 : 0.0);
    }
    std::ofstream(keypoints / ("clip_" + std::to_string(100000000000 + t) + "_keypoints.json"))
        << R"({"version":1.3,"people":[{"pose_keypoints_2d":[)" << body.str() << "]}]}";
  }
  fs::path dir = scratch() / "overlay";
  Result r = shell(in.args() + " --camera framing --size 64x48 --no-mark --overlay " +
                   keypoints.string() + " --out " + dir.string() + "/");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(near(pixel(dir / "frame_000000.png", 64, 4, 24), {255, 60, 40}));
  EXPECT_TRUE(near(pixel(dir / "frame_000005.png", 64, 4, 24), {255, 255, 255}))
      << "frames past the keypoint files get no overlay";

  std::ofstream(keypoints / "clip_100000000009_keypoints.json")
      << R"({"people":[{"pose_keypoints_2d":[1,2]}]})";
  r = shell(in.args() + " --overlay " + keypoints.string() + " --out " + dir.string() + "/");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("clip_100000000009_keypoints.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pose_keypoints_2d"), std::string::npos) << r.output;
}

TEST(RenderCommand, MissingFfmpegNamesThePackage) {
  const Inputs& in = inputs();
  fs::path out = scratch() / "missing.mp4";
  Result r =
      shell("VKG_FFMPEG=/nonexistent/ffmpeg " + in.args() + " --size 64x64 --out " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("install the Debian package ffmpeg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCommand, FfmpegDyingMidStreamLeavesNoFile) {
  const Inputs& in = inputs();
  fs::path dir = scratch() / "dying";
  fs::create_directories(dir);
  fs::path fake = scratch() / "dying_ffmpeg.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\nhead -c 50000 > /dev/null\necho 'simulated encoder crash' >&2\nexit 3\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  fs::path out = dir / "video.mp4";
  Result r = shell("VKG_FFMPEG=" + fake.string() + " " + in.args() + " --size 64x64 --out " +
                   out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("ffmpeg exited with status 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("simulated encoder crash"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir)) << "neither the video nor a temporary file is left";
}

// An ffmpeg that reads nothing must not block render forever, nor one that exits 0 without
// writing an MP4 give exit 0 and a broken file.
TEST(RenderCommand, AHungOrLyingFfmpegIsAFailure) {
  const Inputs& in = inputs();
  fs::path dir = scratch() / "hung";
  fs::create_directories(dir);
  fs::path hung = scratch() / "hung_ffmpeg.sh", lying = scratch() / "lying_ffmpeg.sh";
  std::ofstream(hung) << "#!/bin/sh\nexec sleep 600\n";
  // The output is its last argument; it reads everything and writes garbage there.
  std::ofstream(lying) << "#!/bin/sh\ncat > /dev/null\nfor a; do out=$a; done\n"
                          "echo garbage > \"$out\"\nexit 0\n";
  fs::permissions(hung, fs::perms::owner_all);
  fs::permissions(lying, fs::perms::owner_all);
  const fs::path out = dir / "video.mp4";
  const auto start = std::chrono::steady_clock::now();
  Result r = shell("VKG_FFMPEG_STALL_SECONDS=1 VKG_FFMPEG=" + hung.string() + " " + in.args() +
                   " --size 256x256 --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("it read nothing for 1 s: hung"), std::string::npos) << r.output;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
  r = shell("VKG_FFMPEG=" + lying.string() + " " + in.args() + " --size 64x64 --out " +
            out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("wrote no complete MP4"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir)) << "neither the video nor a temporary file is left";
}

// Speech below 4 kHz has nothing to hear (a 1 Hz header would make 3000 frames of video).
TEST(RenderCommand, AudioBelowSpeechRatesIsRefused) {
  const Inputs& in = inputs();
  fs::path slow = scratch() / "one_hz.wav";
  ASSERT_EQ(
      shell("ffmpeg -v error -y -f lavfi -i sine=duration=1 -ar 16000 " + slow.string()).status, 0);
  // The rate fields of the canonical 44-byte header: 1 sample and 2 bytes a second.
  std::string wav = io::read_file(slow);
  const uint32_t rate = 1, bytes = 2;
  wav.replace(24, 4, reinterpret_cast<const char*>(&rate), 4);
  wav.replace(28, 4, reinterpret_cast<const char*>(&bytes), 4);
  std::ofstream(slow, std::ios::binary) << wav;
  fs::path out = scratch() / "one_hz.mp4";
  Result r = shell(in.args() + " --audio " + slow.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("one_hz.wav: sample rate 1 Hz; speech needs 4000"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCommand, BadOptionsAreInputErrors) {
  const Inputs& in = inputs();
  fs::path out = scratch() / "bad.mp4";
  for (std::string bad : {" --size 65x64", " --size 0x10", " --size 4x4", " --size 16x15",
                          " --size big", " --pass depth", " --camera sideways", " --color 2,0,0"}) {
    Result r = shell(in.args() + bad + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_EQ(r.output.rfind("error: ", 0), 0u) << r.output;
  }
  fs::path blip = scratch() / "blip.wav";  // 10 ms: not even half a frame
  ASSERT_EQ(
      shell("ffmpeg -v error -y -f lavfi -i sine=duration=0.01 -ar 16000 " + blip.string()).status,
      0);
  Result short_audio = shell(in.args() + " --audio " + blip.string() + " --out " + out.string());
  EXPECT_EQ(short_audio.status, 2) << short_audio.output;
  EXPECT_NE(short_audio.output.find("blip.wav"), std::string::npos) << short_audio.output;
  Result r =
      shell(std::string(VKGESTURE_BINARY) + " render --model " + in.model.string() + " --motion " +
            (scratch() / "nonexistent.npz").string() + " --out " + out.string());
  EXPECT_NE(r.status, 0) << r.output;  // the motion reader's own error
  EXPECT_NE(r.output.find("nonexistent.npz"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace vkg
