// The study report as `cagex study` and `cagex report STUDY_DIR` write it:
// pictures when an X display opens (else a note on stderr and none), then
// the paths written on stdout unless quiet. Defined in cmd_study.cpp.
#pragma once

#include <filesystem>

#include "cagex/report/report.h"

namespace cagex::cli {

void write_study_report_and_say(const std::filesystem::path& study_dir, reporting::StudyReportOptions options,
                                bool quiet);

}  // namespace cagex::cli
