// vkgesture contact-sheet: a grid of evenly spaced frames of a motion, each with its time.
#include <cstdio>
#include <memory>
#include <string>

#include "body/model.h"
#include "body/motion.h"
#include "io/error.h"
#include "render/sheets.h"
#include "runtime/device.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct ContactSheetOptions {
  std::string model, motion, out, camera = "framing";
  render::SheetOptions sheet;
};

void run_contact_sheet(ContactSheetOptions o) {
  try {
    o.sheet.camera = render::parse_camera(o.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  body::Model model = body::load_model(o.model);
  body::Motion motion = body::read_motion(o.motion, model.num_betas, model.num_expression);
  Device device;
  render::Picture sheet = render::contact_sheet(device, model, motion, o.sheet);
  render::write_png(o.out, sheet);
  std::printf("contact sheet of %zu frames (%ux%u) -> %s\n",
              render::sheet_frames(motion.frames, o.sheet.count).size(), sheet.width, sheet.height,
              o.out.c_str());
}

}  // namespace

void add_contact_sheet(CLI::App& app) {
  auto* cmd = app.add_subcommand("contact-sheet", "A grid of evenly spaced frames with times");
  auto o = std::make_shared<ContactSheetOptions>();
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  cmd->add_option("--motion", o->motion, "Motion .npz")->required();
  cmd->add_option("--out", o->out, "sheet.png")->required();
  cmd->add_option("--count", o->sheet.count, "Frames shown")
      ->check(CLI::Range(1u, 400u))
      ->capture_default_str();
  cmd->add_option("--columns", o->sheet.columns, "Frames per row")
      ->check(CLI::Range(1u, 40u))
      ->capture_default_str();
  cmd->add_option("--cell", o->sheet.cell, "Pixels per frame (square)")
      ->check(CLI::Range(16u, 2048u))
      ->capture_default_str();
  cmd->add_option("--camera", o->camera, "fit | framing")->capture_default_str();
  cmd->callback([o] { run_contact_sheet(*o); });
}

}  // namespace vkg::cli
