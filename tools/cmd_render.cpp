// vkgesture render: a motion rendered offscreen on the GPU, streamed to an MP4 through
// ffmpeg (with the speech muxed in) or written as a PNG sequence; also the conditioning
// maps for neural renderers (--pass normal|depth|parts); --list renders many motions, spread
// over mpirun's ranks.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <unistd.h>

#include "audio/clock.h"
#include "audio/decode.h"
#include "body/model.h"
#include "body/motion.h"
#include "fitting/openpose.h"
#include "io/atomic_folder.h"
#include "io/error.h"
#include "io/input_file.h"
#include "io/outputs.h"
#include "io/path_list.h"
#include "parallel/communicator.h"
#include "render/compose.h"
#include "render/pictures.h"
#include "render/render_motion.h"
#include "render/video.h"
#include "render/video_reader.h"
#include "render/yuv420.h"
#include "runtime/device.h"
#include "tools/clip_list.h"
#include "tools/commands.h"
#include "tools/video_size.h"

namespace vkg::cli {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string model, motion, audio, out, list, size = "1080x1080", camera = "fit", pass = "shaded";
  std::string colour = "0.70,0.72,0.78", background, overlay;
  double fps = 30;
  uint32_t msaa = 4;
  bool no_mark = false;
  bool floor = false;
};

std::array<float, 3> parse_colour(const std::string& text) {
  std::array<float, 3> c{};
  char extra = 0;
  if (std::sscanf(text.c_str(), "%f,%f,%f%c", &c[0], &c[1], &c[2], &extra) != 3 ||
      std::any_of(c.begin(), c.end(), [](float v) { return !(v >= 0 && v <= 1); }))
    throw InputError("--color: expected three values in [0, 1] like 0.7,0.72,0.78, got '" + text +
                     "'");
  return c;
}

bool is_image(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

bool is_folder(const std::string& out) {
  return !out.empty() && (out.back() == '/' || fs::is_directory(out));
}

// The job every clip shares, from the options: size, pass, camera, colours.
render::RenderJob base_job(const RenderOptions& o) {
  const auto size = parse_size(o.size);
  render::RenderJob job;
  job.raster.width = size.first;
  job.raster.height = size.second;
  job.raster.msaa = o.msaa;
  job.raster.colour = parse_colour(o.colour);
  job.fps = o.fps;
  job.floor = o.floor;
  try {
    job.raster.pass = render::parse_pass(o.pass);
    job.camera = render::parse_camera(o.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  return job;
}

// What one clip reads and writes.
struct RenderClip {
  std::string motion, audio, out;
};

struct Rendered {
  int64_t frames = 0;
  double seconds = 0;
  bool y_up = false;  // render_motion framed a y-up (BEAT2) motion the fitting camera could not
};

// The refusal of a map pass into a video, before any work (`what` names the option or line).
void require_folder_for_maps(const render::RenderJob& job, const RenderOptions& o,
                             const std::string& out, const std::string& what) {
  if (!is_folder(out) && job.raster.pass != render::Pass::Shaded)
    throw InputError(what + ": --pass " + o.pass + " writes PNGs: give a folder ending in /");
}

// `device` is asked for once the clip's inputs are read, so that bad input is refused before
// the GPU is touched.
Rendered render_clip(const std::function<Device&()>& get_device, const body::Model& model,
                     const RenderOptions& o, render::RenderJob job, const RenderClip& clip,
                     bool progress) {
  // Plain variables, not a structured binding: the frame callback captures them, which clang
  // before 16 (clang-tidy here) cannot parse.
  const uint32_t width = job.raster.width, height = job.raster.height;
  const bool folder = is_folder(clip.out);
  body::Motion motion = body::read_motion(clip.motion, model.num_betas, model.num_expression);
  if (!clip.audio.empty()) {
    audio::require_speech_sample_rate(clip.audio);
    audio::Audio speech = audio::decode(clip.audio);
    audio::Clock clock(o.fps, speech.sample_rate, int64_t(speech.samples.size()));
    job.frames = clock.frames();  // the audio is the clock: the video covers it to the frame
    if (job.frames == 0)
      throw InputError(clip.audio + ": shorter than half a frame at " + std::to_string(o.fps) +
                       " fps; nothing to render");
  }
  render::FrameOverlays overlays;
  overlays.clear = job.raster.background;
  overlays.mark = !o.no_mark;
  if (!o.background.empty()) {
    if (is_image(o.background))
      overlays.still = render::read_picture(o.background, width, height);
    else
      overlays.footage = std::make_unique<render::VideoReader>(o.background, width, height, o.fps);
  }
  // The person `fit` would follow.
  if (!o.overlay.empty()) overlays.keypoints = fitting::read_keypoints(o.overlay);

  // A plain video (nothing composited on the host) takes the frames as the GPU converts them
  // to yuv420p, marked by render_motion (sizes the GPU converts; others go as RGBA).
  Device& device = get_device();
  const bool direct =
      !folder && overlays.only_mark() && render::gpu_yuv420_size(device.info(), width, height);
  job.yuv420 = direct;
  job.mark = direct && overlays.mark;

  std::unique_ptr<render::VideoWriter> video;
  // A PNG sequence appears whole or not at all (a full disk leaves no partial folder).
  std::unique_ptr<io::AtomicFolder> pictures;
  if (folder) {
    pictures = std::make_unique<io::AtomicFolder>(clip.out);
  } else {
    render::VideoSettings settings;
    settings.width = width;
    settings.height = height;
    settings.fps = o.fps;
    settings.audio = clip.audio;
    settings.yuv420_input = direct;
    try {
      video = std::make_unique<render::VideoWriter>(clip.out, settings);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--size: ") + e.what());
    }
  }
  render::Picture frame{width, height, std::vector<std::byte>(size_t(width) * height * 4)};
  int64_t count = 0;
  auto start = std::chrono::steady_clock::now();
  const int64_t total = render::frame_count(motion, job);
  render::render_motion(device, model, motion, job, [&](int64_t t, std::span<const std::byte> px) {
    ++count;
    if (progress)
      std::fprintf(stderr, "\rframe %lld / %lld", static_cast<long long>(count),
                   static_cast<long long>(total));
    if (job.raster.pass != render::Pass::Shaded) {
      char name[32];
      std::snprintf(name, sizeof(name), "%s_%06lld.png", o.pass.c_str(), static_cast<long long>(t));
      render::write_pass_png(job.raster.pass, pictures->temp_path() / name, width, height, px);
      return;
    }
    if (direct) {
      video->write(px);
      return;
    }
    std::memcpy(frame.rgba.data(), px.data(), frame.rgba.size());
    render::compose_frame(frame, t, overlays);
    if (video) {
      video->write(frame.rgba);
    } else {
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(t));
      render::write_png(pictures->temp_path() / name, frame);
    }
  });
  if (progress) std::fprintf(stderr, "\n");
  if (video) video->finish();
  if (pictures) pictures->commit();
  return {count, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          render::camera_for_motion(job.camera, motion) != job.camera};
}

void render_one(const RenderOptions& o) {
  if (o.motion.empty() || o.out.empty())
    throw InputError("render: give --motion MOTION.npz and --out VIDEO, or --list LIST");
  const render::RenderJob job = base_job(o);
  require_folder_for_maps(job, o, o.out, "--out " + o.out);
  const body::Model model = body::load_model(o.model);
  std::optional<Device> device;
  const Rendered r = render_clip([&device]() -> Device& { return device.emplace(); }, model, o, job,
                                 {o.motion, o.audio, o.out}, isatty(fileno(stderr)));
  std::printf(
      "rendered %lld frames of %ux%u (%s pass, %s camera%s) in %.2f s (%.1f frames/s) -> %s\n",
      static_cast<long long>(r.frames), job.raster.width, job.raster.height, o.pass.c_str(),
      r.y_up ? "framing" : o.camera.c_str(),
      r.y_up ? ": the motion is in SMPL-X's y-up axes, not the fitting camera's" : "", r.seconds,
      double(r.frames) / r.seconds, o.out.c_str());
}

// The inputs and outputs of every line, checked together before any clip starts.
void check_list(const RenderOptions& o, const render::RenderJob& job,
                const std::vector<io::PathListLine>& lines) {
  std::vector<fs::path> inputs{o.model, o.list, o.background};
  for (const io::PathListLine& line : lines)
    for (size_t k = 0; k < line.paths.size(); ++k) {
      if (k == 1) continue;  // the output
      try {
        io::require_regular_file(line.paths[k]);
      } catch (const InputError& e) {
        throw InputError(line.where + ": " + e.what());
      }
      inputs.push_back(line.paths[k]);
    }
  // The videos first, then the PNG folders against them all (a video inside a folder that
  // another line fills is refused whichever line comes first), as check_files does.
  io::Outputs files(inputs);
  std::vector<fs::path> taken = inputs;
  for (const io::PathListLine& line : lines) {
    const fs::path& out = line.paths[1];
    require_folder_for_maps(job, o, out, line.where + " " + out.string());
    if (is_folder(out)) continue;
    files.add(out, line.where);
    taken.push_back(out);
  }
  for (const io::PathListLine& line : lines) {
    const fs::path& out = line.paths[1];
    if (!is_folder(out)) continue;
    io::check_output_folder(out, line.where, taken);
    taken.push_back(out);
  }
}

// --list: every line's motion rendered with the same options, the clips spread over mpirun's
// ranks (tools/clip_list.h), one device a rank.
void render_list(const RenderOptions& o) {
  parallel::Communicator& ranks = parallel::world();
  run_clip_list(ranks, "rendered", [&o] {
    const std::vector<io::PathListLine> lines =
        io::read_path_list(o.list, 2, 3, "MOTION.npz OUT.mp4 [SPEECH.wav]");
    const render::RenderJob job = base_job(o);
    check_list(o, job, lines);
    auto model = std::make_shared<const body::Model>(body::load_model(o.model));
    // Made on a rank's first clip: a rank without clips (more ranks than clips) needs none.
    auto device = std::make_shared<std::optional<Device>>();
    ClipList list;
    for (const io::PathListLine& line : lines)
      list.names.push_back(line.where + " " + line.paths[0].string() + " -> " +
                           line.paths[1].string());
    list.run = [&o, lines, job, model, device](size_t i) {
      const std::vector<fs::path>& paths = lines[i].paths;
      const RenderClip clip{paths[0], paths.size() > 2 ? paths[2].string() : std::string(),
                            paths[1]};
      const auto get_device = [&device]() -> Device& {
        if (!*device) device->emplace();
        return **device;
      };
      const Rendered r = render_clip(get_device, *model, o, job, clip, false);
      char text[120];
      std::snprintf(text, sizeof text, "%lld frames in %.2f s (%.1f frames/s)",
                    static_cast<long long>(r.frames), r.seconds, double(r.frames) / r.seconds);
      return std::string(text);
    };
    return list;
  });
}

void run_render(const RenderOptions& o) {
  if (o.list.empty())
    render_one(o);
  else
    render_list(o);
}

}  // namespace

void add_render(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render a motion to an MP4 (or PNGs) on the GPU");
  auto o = std::make_shared<RenderOptions>();
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  auto* motion = cmd->add_option("--motion", o->motion, "Motion .npz");
  auto* audio = cmd->add_option("--audio", o->audio, "Speech to mux as AAC; sets the frame count");
  auto* out = cmd->add_option("--out", o->out, "video.mp4, or a folder (DIR/) for a PNG sequence");
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT (even for MP4)")->capture_default_str();
  cmd->add_option("--fps", o->fps, "Frames per second")
      ->check(CLI::Range(1.0, 240.0))
      ->capture_default_str();
  cmd->add_option("--msaa", o->msaa, "Samples per pixel (clamped to the device's limit)")
      ->check(CLI::IsMember({1u, 2u, 4u, 8u}))
      ->capture_default_str();
  cmd->add_option("--camera", o->camera, "fit (the fitting camera) | framing | orbit")
      ->capture_default_str();
  cmd->add_option("--pass", o->pass, "shaded | normal | depth | parts (PNG folder only)")
      ->capture_default_str();
  cmd->add_option("--color", o->colour, "Material colour r,g,b in [0,1]")->capture_default_str();
  cmd->add_option("--background", o->background,
                  "Image (.png/.jpg) or video to composite the body over (fitting QA)");
  auto* overlay =
      cmd->add_option("--overlay", o->overlay,
                      "Folder of OpenPose *_keypoints.json (one per frame) drawn over the render");
  cmd->add_option("--list", o->list,
                  "Text file of clips, one 'MOTION.npz OUT.mp4 [SPEECH.wav]' a line, rendered "
                  "one by one (spread over the ranks under mpirun) instead of --motion")
      ->excludes(motion)
      ->excludes(audio)
      ->excludes(out)
      ->excludes(overlay);
  cmd->add_flag("--floor", o->floor, "A floor under the body with a soft contact shadow");
  cmd->add_flag("--no-mark", o->no_mark,
                "Omit the visible 'generated' mark (disclosing synthetic content is then the "
                "user's responsibility)");
  cmd->callback([o] { run_render(*o); });
}

}  // namespace vkg::cli
