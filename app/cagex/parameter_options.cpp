// Stage parameters as command-line options (parameter_options.h).
#include "parameter_options.h"

#include "cagex/pipeline/parameters.h"

namespace cagex::cli {

void add_parameter_options(CLI::App* sub, ParameterOptions& args, const std::set<std::string>& skip) {
  for (const ParameterInfo& info : parameter_table()) {
    if (info.cli.empty() || skip.count(info.key)) continue;
    CLI::Option* o = nullptr;
    if (info.type == ParameterType::Bool) {
      args.flags[info.key] = false;
      o = sub->add_flag(info.cli + ",!--no-" + info.cli.substr(2), args.flags[info.key], parameter_help(info));
    } else {
      o = sub->add_option(info.cli, args.text[info.key], parameter_help(info));
    }
    args.options[info.key] = o;
  }
}

void apply_parameter_options(const ParameterOptions& args, PipelineParams& p) {
  for (const ParameterInfo& info : parameter_table()) {
    auto it = args.options.find(info.key);
    if (it == args.options.end() || it->second->count() == 0) continue;
    if (info.type == ParameterType::Bool) set_parameter(p, info.key, args.flags.at(info.key), info.cli);
    else set_parameter_text(p, info.key, args.text.at(info.key), info.cli);
  }
}

}  // namespace cagex::cli
