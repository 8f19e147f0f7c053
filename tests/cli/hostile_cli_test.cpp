// The command line against a user's mistakes and hostile files: outputs that would destroy
// inputs or each other, locations that are not regular files or do not exist, inputs that
// block or never end, and values that would produce Inf/NaN. Each must exit 2 with one line
// naming the file, before any work, leaving every file as it was.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "body/motion.h"
#include "io/atomic_file.h"
#include "io/npz.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("vkg_hostile_cli_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

struct Result {
  int code = -1;
  std::string error;  // stderr
  std::string output;
};

// Runs vkgesture with `args` (already quoted as needed) under a 60 s timeout.
Result run(const std::string& args) {
  auto err = scratch() / "stderr.txt", out = scratch() / "stdout.txt";
  std::string command = "timeout 60 " + std::string(VKGESTURE_BINARY) + " " + args + " > " +
                        out.string() + " 2> " + err.string();
  int status = std::system(command.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.error = io::read_file(err);
  r.output = io::read_file(out);
  return r;
}

void expect_input_error(const Result& r, const std::string& fragment) {
  EXPECT_EQ(r.code, 2) << r.error;
  EXPECT_NE(r.error.find(fragment), std::string::npos) << r.error;
  EXPECT_EQ(std::count(r.error.begin(), r.error.end(), '\n'), 1) << r.error;
}

// Quoted for the shell.
std::string q(const fs::path& p) {
  std::string quoted(1, '\'');
  quoted.append(p.string());
  quoted.push_back('\'');
  return quoted;
}

// A model and a 3-frame motion, made once.
const fs::path& model_file() {
  static const fs::path path = [] {
    auto p = scratch() / "body.npz";
    EXPECT_EQ(run("make-model --out " + q(p)).code, 0);
    return p;
  }();
  return path;
}

fs::path write_motion(const std::string& name, int frames, double pose_value = 0.1) {
  body::Motion m;
  m.frames = frames;
  m.poses.assign(size_t(frames) * 165, pose_value);
  m.translation.assign(size_t(frames) * 3, 0.0);
  m.betas.assign(16, 0.2);
  m.expressions.assign(size_t(frames) * 10, 0.0);
  auto path = scratch() / name;
  body::write_motion(path, m);
  return path;
}

std::string skin(const fs::path& motion) {
  return "skin --model " + q(model_file()) + " --motion " + q(motion);
}

// A canonical WAV by hand, so that any header value can be written: PCM16, or float32
// (format 3) when `float_samples`.
fs::path write_wav(const std::string& name, uint32_t rate, const std::vector<float>& samples,
                   bool float_samples) {
  std::string data;
  for (float s : samples) {
    if (float_samples) {
      data.append(reinterpret_cast<const char*>(&s), 4);
    } else {
      int16_t v = int16_t(std::max(-1.0f, std::min(1.0f, s)) * 32767);
      data.append(reinterpret_cast<const char*>(&v), 2);
    }
  }
  uint16_t format = float_samples ? 3 : 1, channels = 1, bits = float_samples ? 32 : 16;
  uint16_t block = uint16_t(bits / 8);
  uint32_t byte_rate = uint32_t(uint64_t(rate) * block > 0xFFFFFFFFu ? 0xFFFFFFFFu : rate * block);
  std::string fmt, body;
  auto put = [](std::string& to, auto value) {
    to.append(reinterpret_cast<const char*>(&value), sizeof value);
  };
  put(fmt, format), put(fmt, channels), put(fmt, rate), put(fmt, byte_rate);
  put(fmt, block), put(fmt, bits);
  body.append("WAVEfmt ");
  put(body, uint32_t(fmt.size()));
  body.append(fmt);
  body.append("data");
  put(body, uint32_t(data.size()));
  body.append(data);
  std::string file("RIFF");
  put(file, uint32_t(body.size()));
  file.append(body);
  auto path = scratch() / name;
  std::ofstream(path, std::ios::binary) << file;
  return path;
}

std::vector<float> tone(size_t n) {
  std::vector<float> s(n);
  for (size_t i = 0; i < n; ++i) s[i] = 0.3f * float(std::sin(0.05 * double(i)));
  return s;
}

TEST(OutputSafety, AnOutputThatIsAnInputIsRefused) {
  auto motion = write_motion("m.npz", 3);
  std::string before = io::read_file(motion), model_before = io::read_file(model_file());
  expect_input_error(run(skin(motion) + " --out " + q(motion)), "is also an input");
  expect_input_error(
      run(skin(motion) + " --cpu --out " + q(scratch() / "v.npy") + " --joints " + q(model_file())),
      "is also an input");
  EXPECT_EQ(io::read_file(motion), before);
  EXPECT_EQ(io::read_file(model_file()), model_before);
  // The same file under another name (a symbolic link) is the same file.
  auto link = scratch() / "link_to_m.npz";
  fs::remove(link);
  fs::create_symlink(motion, link);
  expect_input_error(run(skin(motion) + " --out " + q(link)), "is also an input");

  auto wav = write_wav("x.wav", 16000, tone(16000), false);
  std::string wav_before = io::read_file(wav);
  expect_input_error(run("features " + q(wav) + " --out " + q(wav)), "is also an input");
  EXPECT_EQ(io::read_file(wav), wav_before);
}

TEST(OutputSafety, TwoOutputsCannotBeOneFile) {
  auto motion = write_motion("two.npz", 2);
  auto out = scratch() / "same.npy";
  expect_input_error(run(skin(motion) + " --cpu --out " + q(out) + " --joints " + q(out)),
                     "is also the output of --out");
  EXPECT_FALSE(fs::exists(out));
}

TEST(OutputSafety, NonRegularOutputsAreNeverReplaced) {
  auto motion = write_motion("fifo_out.npz", 2);
  auto fifo = scratch() / "out_fifo.npy";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_input_error(run(skin(motion) + " --cpu --out " + q(fifo)), "is not a regular file");
  EXPECT_TRUE(fs::is_fifo(fifo));
  expect_input_error(run(skin(motion) + " --cpu --out /dev/null"), "/dev/null: exists and is not");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  auto folder = scratch() / "a_folder";
  fs::create_directories(folder);
  expect_input_error(run(skin(motion) + " --cpu --out " + q(folder.string() + "/")),
                     "names a folder");
  expect_input_error(run(skin(motion) + " --cpu --out " + q(folder)), "is a folder");
}

TEST(OutputSafety, EveryOutputLocationIsCheckedBeforeTheWork) {
  auto motion = write_motion("early.npz", 2);
  auto out = scratch() / "early_v.npy";
  auto start = std::chrono::steady_clock::now();
  expect_input_error(run(skin(motion) + " --cpu --out " + q(out) + " --joints " +
                         q(scratch() / "no_such_folder" / "j.npy")),
                     "no_such_folder does not exist");
  EXPECT_FALSE(fs::exists(out));  // --out was not written either
  // Refused before the model was loaded or a frame skinned.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
  auto wav = write_wav("early.wav", 16000, tone(16000), false);
  expect_input_error(run("features " + q(wav) + " --out " + q(scratch() / "nowhere" / "f.npy")),
                     "nowhere does not exist");
}

TEST(OutputSafety, AReadOnlyFolderIsRefusedBeforeTheWork) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write into any folder";
  auto motion = write_motion("readonly.npz", 2);
  auto folder = scratch() / "read_only";
  fs::create_directories(folder);
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  expect_input_error(run(skin(motion) + " --cpu --out " + q(folder / "v.npy")), "is not writable");
  fs::permissions(folder, fs::perms::owner_all);
}

TEST(OutputSafety, SkinWritesBothOutputsWhenAllSucceeded) {
  auto motion = write_motion("ok.npz", 3);
  auto v = scratch() / "ok_v.npy", j = scratch() / "ok_j.npy";
  Result r = run(skin(motion) + " --cpu --out " + q(v) + " --joints " + q(j));
  ASSERT_EQ(r.code, 0) << r.error;
  // 16 betas against a model file with 10 shape columns: said, not silent.
  EXPECT_NE(r.output.find("the motion has 16 shape coefficients; using 10"), std::string::npos)
      << r.output;
  io::Array vertices = io::read_npy(v);
  EXPECT_EQ(vertices.shape, (std::vector<size_t>{3, 10475, 3}));
  EXPECT_EQ(io::read_npy(j).shape, (std::vector<size_t>{3, 127, 3}));
  for (const auto& entry : fs::directory_iterator(scratch()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// Peak resident memory (bytes) of one vkgesture run, which must succeed.
long peak_memory_of(const std::vector<std::string>& args) {
  pid_t child = ::fork();
  if (child == 0) {
    std::vector<char*> argv = {const_cast<char*>(VKGESTURE_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!::freopen("/dev/null", "w", stdout)) ::_exit(126);
    ::execv(VKGESTURE_BINARY, argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ::wait4(child, &status, 0, &usage);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return usage.ru_maxrss * 1024L;
}

// Frames stream to the files batch by batch: four times the frames, the same memory, where
// holding the whole clip would grow with it.
TEST(OutputSafety, SkinMemoryDoesNotGrowWithTheClip) {
  if (kAddressSanitizer) GTEST_SKIP() << "under ASan, peak memory measures its quarantine";
  long peak[2];
  int frames[2] = {50, 200};
  for (int i = 0; i < 2; ++i) {
    auto motion = write_motion("long_" + std::to_string(frames[i]) + ".npz", frames[i]);
    peak[i] = peak_memory_of({"skin", "--batch", "16", "--model", model_file().string(), "--motion",
                              motion.string(), "--out", (scratch() / "long_v.npy").string(),
                              "--joints", (scratch() / "long_j.npy").string()});
  }
  // 150 more frames of output are 19 MB of vertices alone.
  EXPECT_LT(peak[1] - peak[0], 8L << 20) << peak[0] << " -> " << peak[1];
  EXPECT_EQ(io::read_npy(scratch() / "long_v.npy").shape, (std::vector<size_t>{200, 10475, 3}));
}

TEST(HostileInputs, FifosDevicesAndFoldersAreRefusedAtOnce) {
  auto fifo = scratch() / "in_fifo.npy";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto start = std::chrono::steady_clock::now();
  expect_input_error(
      run("features " + q(fifo) + " --feature-fps 50 --out " + q(scratch() / "f.npy")),
      "in_fifo.npy: is not a regular file");
  auto zero = scratch() / "zero_motion.npz";
  fs::remove(zero);
  fs::create_symlink("/dev/zero", zero);
  expect_input_error(run(skin(zero) + " --out " + q(scratch() / "v.npy")),
                     "zero_motion.npz: is not a regular file");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  auto folder = scratch() / "folder.npz";
  fs::create_directories(folder);
  expect_input_error(run(skin(folder) + " --out " + q(scratch() / "v.npy")),
                     "folder.npz: is a directory");
  auto npy_folder = scratch() / "folder.npy";
  fs::create_directories(npy_folder);
  expect_input_error(
      run("features " + q(npy_folder) + " --feature-fps 50 --out " + q(scratch() / "f.npy")),
      "folder.npy: is a directory");
}

TEST(HostileInputs, PosesBeyondFloatRangeAreRefused) {
  // 1e39 is finite in float64 (write_motion keeps float32, so write the file directly).
  std::vector<double> poses(2 * 165, 0.0), trans(6, 0.0), betas(10, 0.0);
  poses[3] = 1e39;
  auto path = scratch() / "huge_pose.npz";
  io::write_npz(path, {{"poses", io::make_array(std::span<const double>(poses), {2, 165})},
                       {"trans", io::make_array(std::span<const double>(trans), {2, 3})},
                       {"betas", io::make_array(std::span<const double>(betas), {10})}});
  expect_input_error(run(skin(path) + " --out " + q(scratch() / "v.npy")),
                     "huge_pose.npz: poses: element 3 = ");
}

TEST(HostileInputs, AudioThatWouldGiveNonFiniteFeaturesIsRefused) {
  std::vector<float> samples = tone(16000);
  samples[100] = 3e38f;
  samples[200] = -3e38f;
  auto wav = write_wav("loud_float.wav", 16000, samples, true);
  auto out = scratch() / "loud.npy";
  expect_input_error(run("features " + q(wav) + " --out " + q(out)), "loud_float.wav: sample 100");
  EXPECT_FALSE(fs::exists(out));
}

TEST(HostileInputs, CheapChecksComeFirst) {
  auto start = std::chrono::steady_clock::now();
  // 400 kB at 8 Hz would cost a minute and gigabytes of work: refused before any.
  expect_input_error(run("features " + q(write_wav("eight_hz.wav", 8, tone(200000), false)) +
                         " --out " + q(scratch() / "f.npy")),
                     "sample rate 8 Hz; speech features need 4000 to 1000000 Hz");
  expect_input_error(run("features " + q(write_wav("fast.wav", 2147483647u, tone(1000), false)) +
                         " --out " + q(scratch() / "f.npy")),
                     "sample rate 2147483647 Hz");
  expect_input_error(run("features " + q(write_wav("short.wav", 16000, tone(100), false)) +
                         " --out " + q(scratch() / "f.npy")),
                     "short.wav: 0.006 s is shorter than half a frame");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(HostileInputs, RangeErrorsAreShortAndSayTheRange) {
  auto wav = write_wav("range.wav", 16000, tone(16000), false);
  for (const char* option : {"--fps 0", "--fps 1e300", "--feature-fps 1e-300"}) {
    Result r = run("features " + q(wav) + " " + option + " --out " + q(scratch() / "f.npy"));
    EXPECT_EQ(r.code, 2) << option << ": " << r.error;
    EXPECT_LT(r.error.size(), 200u) << r.error;
    EXPECT_NE(r.error.find("not in range"), std::string::npos) << r.error;
  }
  // Upper-case .NPY is features to import, not audio.
  auto upper = scratch() / "FEATURES.NPY";
  std::ofstream(upper) << "x";
  Result r = run("features " + q(upper) + " --out " + q(scratch() / "f.npy"));
  EXPECT_NE(r.error.find("give --feature-fps"), std::string::npos) << r.error;
}

TEST(HostileInputs, RepeatedNpzMembersNameTheProblem) {
  auto motion = write_motion("dupe_source.npz", 2);
  std::string bytes = io::read_file(motion);
  // betas.npy renamed to poses.npy (the same length): two members called poses.
  for (size_t at = 0; (at = bytes.find("betas.npy", at)) != std::string::npos;)
    bytes.replace(at, 9, "poses.npy");
  auto path = scratch() / "dupe.npz";
  std::ofstream(path, std::ios::binary) << bytes;
  expect_input_error(run(skin(path) + " --out " + q(scratch() / "v.npy")), "dupe.npz: ");
  Result r = run(skin(path) + " --out " + q(scratch() / "v.npy"));
  EXPECT_NE(r.error.find("same name"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace vkg
