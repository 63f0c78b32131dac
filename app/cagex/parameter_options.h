// The stage parameters as command-line options, made from the parameter
// table (parameters.h): one option per table entry with a cli name, Bool
// entries as --x / --no-x flags. cagex run and cagex study share them, so an
// option means the same in both.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <set>
#include <string>

#include "cagex/pipeline/pipeline.h"

namespace cagex::cli {

struct ParameterOptions {
  std::map<std::string, std::string> text;  // parameter key -> option text
  std::map<std::string, bool> flags;        // Bool parameter key -> flag value
  std::map<std::string, CLI::Option*> options;
};

// Adds an option for every table entry with a cli name, except the keys in skip.
void add_parameter_options(CLI::App* sub, ParameterOptions& args, const std::set<std::string>& skip = {});

// Sets every parameter whose option was given (checked by the table; errors
// name the option).
void apply_parameter_options(const ParameterOptions& args, PipelineParams& params);

}  // namespace cagex::cli
