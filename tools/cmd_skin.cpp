#include "tools/commands.h"
namespace vkg::cli {
void add_skin(CLI::App&) {}
}
