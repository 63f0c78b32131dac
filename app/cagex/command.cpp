#include "command.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace cagex::cli {
namespace {
std::vector<std::pair<int, SetupFunction>>& registry() {
  static std::vector<std::pair<int, SetupFunction>> commands;
  return commands;
}
}  // namespace

int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Cancelled: return 130;
    case ErrorKind::IoError: return 4;
    case ErrorKind::NumericalFailure:
    case ErrorKind::Unavailable: return 3;
    default: return 2;  // the input: files, options, project values
  }
}

namespace {
int g_exit_code = 0;
}  // namespace

void set_exit_code(int code) { g_exit_code = code; }
int exit_code_set() { return g_exit_code; }

bool register_command(int order, SetupFunction setup) {
  registry().emplace_back(order, setup);
  return true;
}

void setup_all_commands(CLI::App& app) {
  auto commands = registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& c : commands) c.second(app);
}

}  // namespace cagex::cli
