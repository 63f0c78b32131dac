// The one description of every stage parameter of the pipeline (MeshLab's
// filter contract): key, type, range, choices, one line of help with the
// paper's equation, and how it reads and writes PipelineParams. The command
// line's options (cagex run), the project file's keys, the VTK filters'
// defaults and the window's property panels are all made from this table;
// the default of a parameter is its value in a default-constructed
// PipelineParams, i.e. the stage option struct's member initialiser, so no
// default is stated twice. Every value from any of those places is checked
// here, with a message naming where it came from and the key.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cagex/pipeline/pipeline.h"

namespace cagex {

enum class ParameterStage { Align, Cage, Coordinates, Fit, Refine, Detail, Interpolation };
const char* to_string(ParameterStage stage);  // "align", "cage", ...

enum class ParameterType {
  Bool,
  Int,
  Double,
  Choice,  // one of choices (an enum of lib/core, spelled by its name table)
  Path,
  Matrix,  // 12 or 16 numbers, row-major (the alignment matrix)
};

struct ParameterInfo {
  ParameterStage stage;
  std::string key;    // project-file key path, '.'-separated: "fit.weight"
  std::string cli;    // cagex run option ("--regularize"); empty: project file only
  std::string label;  // the window's label
  ParameterType type = ParameterType::Double;
  double minimum = 0, maximum = 0;   // Int and Double: the accepted closed range
  std::vector<std::string> choices;  // Choice: the names, in display order
  std::string help;                  // one line, with the paper's equation where one applies
  bool in_panel = true;              // shown in the window's property panel
  // Reads the value out of params (JSON: bool, number, string or array).
  std::function<nlohmann::json(const PipelineParams&)> get;
  // Writes an already checked value into params.
  std::function<void(PipelineParams&, const nlohmann::json&)> put;
};

// Every parameter, in stage order.
const std::vector<ParameterInfo>& parameter_table();
// Throws Error(InvalidArgument) "unknown parameter 'x'".
const ParameterInfo& parameter_info(const std::string& key);
// Its value in a default-constructed PipelineParams.
nlohmann::json parameter_default(const ParameterInfo& info);

nlohmann::json get_parameter(const PipelineParams& params, const std::string& key);
// Checks the value against the description (type, integral, finite, range,
// choice) and writes it. origin names where it came from ("p.json",
// "--omega", "window"); errors read "<origin>: <key>: <reason>" and are
// Error(InvalidArgument).
void set_parameter(PipelineParams& params, const std::string& key, const nlohmann::json& value,
                   const std::string& origin);
// The same from text (the command line): parsed by the parameter's type.
void set_parameter_text(PipelineParams& params, const std::string& key, const std::string& text,
                        const std::string& origin);
// Checks every parameter of params (built in code, e.g. by a library user).
void validate_parameters(const PipelineParams& params, const std::string& origin);

// Help text for the command line: "help (default: x; a, b or c)".
std::string parameter_help(const ParameterInfo& info);

}  // namespace cagex
