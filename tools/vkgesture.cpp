// vkgesture: speech to gesture video. Each subcommand is in tools/cmd_<name>.cpp.
#include <cstdio>
#include <exception>
#include <string>

#include "io/error.h"
#include "runtime/profile.h"
#include "tools/commands.h"

namespace {

// Failures are one line on stderr so that scripts can show or grep them.
void print_error(std::string message) {
  for (char& c : message)
    if (c == '\n') c = ' ';
  std::fprintf(stderr, "error: %s\n", message.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vkgesture: speech-driven gesture video synthesis on Vulkan compute"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vkgesture 0.1");
  bool profile = false;
  app.add_flag("--profile", profile, "Print GPU time per dispatch label at exit");
  app.parse_complete_callback([&profile] {
    if (profile) vkg::Profile::global().enable();
  });
  vkg::cli::add_devices(app);
  vkg::cli::add_conformance(app);
  vkg::cli::add_bench(app);
  vkg::cli::add_features(app);
  vkg::cli::add_make_model(app);
  vkg::cli::add_make_speaker(app);
  vkg::cli::add_skin(app);
  vkg::cli::add_forward(app);
  vkg::cli::add_train_step(app);
  vkg::cli::add_train(app);
  vkg::cli::add_generate(app);
  vkg::cli::add_fit(app);
  vkg::cli::add_make_keypoints(app);
  vkg::cli::add_evaluate(app);
  vkg::cli::add_render(app);
  vkg::cli::add_contact_sheet(app);
  vkg::cli::add_trace(app);
  vkg::cli::add_speak(app);
  vkg::cli::add_demo(app);
  vkg::cli::add_chart(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    print_error(e.what());
    return 2;  // a command line we cannot use is bad input (README, "Exit codes")
  } catch (const vkg::InputError& e) {
    print_error(e.what());
    return 2;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
  if (profile) vkg::Profile::global().print(stdout);
  return 0;
}
