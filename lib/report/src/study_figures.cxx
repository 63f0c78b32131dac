// The study report's pictures (report_model.h, render_study_figures): T1 of
// the recommended, the lowest-error and the last-ranked configuration from
// the report's fixed camera (the principal view of T0), coloured by the error
// to the reference with the mean offset removed on one shared range; and the
// ranking as a bar chart drawn by VTK's charts (vtkChartXY, vtkPlotBar).
#include <vtkImageData.h>
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkColor.h>
#include <vtkColorSeries.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkPlot.h>
#include <vtkPlotBar.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <fstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/render.h"
#include "report_model.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace cagex::reporting {
namespace {

constexpr int kPanelWidth = 720, kPanelHeight = 540;
constexpr double kPanelFont = 1.6;
constexpr int kChartWidth = 1400, kChartHeight = 620;

// T1 of a configuration's run folder (T1.obj, T1.off, ...; T1_0.* with several targets).
std::optional<fs::path> t1_file(const fs::path& run) {
  std::error_code ec;
  for (const char* stem : {"T1", "T1_0"})
    for (const char* ext : {".obj", ".off", ".ply", ".stl", ".vtp"})
      if (fs::is_regular_file(run / (std::string(stem) + ext), ec)) return run / (std::string(stem) + ext);
  return std::nullopt;
}

}  // namespace

std::optional<fs::path> study_input_path(const json& inputs, const char* key, const fs::path& study_dir) {
  if (!inputs.contains(key)) return std::nullopt;
  const json& v = inputs.at(key);
  const json& first = v.is_array() ? (v.empty() ? json() : v.at(0)) : v;
  if (!first.is_string() || first.get<std::string>().empty()) return std::nullopt;
  const fs::path p = first.get<std::string>();
  std::error_code ec;
  for (const fs::path& c : {p, study_dir / p, study_dir.parent_path() / p})
    if (fs::is_regular_file(c, ec)) return fs::absolute(c).lexically_normal();
  return std::nullopt;
}

StudyFigures render_study_figures(const json& study, const fs::path& dir, const fs::path& images_dir) {
  vtk::require_display();
  StudyFigures fig;
  std::error_code ec;
  fs::create_directories(images_dir, ec);
  const json& configs = study.at("configurations");
  const bool by_error = study.value("ranked_by", "") == "error_rms_offset_removed";
  const char* measure = by_error ? "error_rms_offset_removed" : "cv_residual_relative";

  // ---- T1 of the recommended, the lowest-error and the last-ranked configuration.
  std::vector<const json*> ran;
  for (const json& c : configs)
    if (c.value("status", std::string("ok")) != "failed") ran.push_back(&c);
  const json inputs = study.value("inputs", json::object());
  const std::optional<fs::path> t0_path = study_input_path(inputs, "t0", dir);
  const std::optional<fs::path> ref_path = study_input_path(inputs, "reference", dir);
  if (ran.empty()) {
    fig.notes.push_back("no configuration ran: no pictures of T1");
  } else if (!t0_path) {
    fig.notes.push_back("T0 (study.json inputs.t0) was not found: no pictures of T1");
  } else {
    struct Shown {
      const json* config;
      std::string why;
    };
    std::vector<Shown> shown{{ran.front(), "recommended"}};
    if (by_error && study.contains("lowest_error")) {
      const std::string name = study.at("lowest_error").at("name").get<std::string>();
      for (const json* c : ran)
        if (c->at("name") == name && c != ran.front()) shown.push_back({c, "lowest error"});
    }
    if (ran.back() != ran.front() && (shown.size() < 2 || shown.back().config != ran.back()))
      shown.push_back({ran.back(), "last ranked"});
    const SurfaceMesh t0 = read_mesh(*t0_path);
    std::optional<SurfaceMesh> reference;
    if (ref_path) reference = read_mesh(*ref_path);
    const vtk::ViewFrame view = vtk::principal_view(t0.V);
    std::vector<vtk::RenderPanel> panels;
    std::vector<QualityMap> maps;
    std::vector<SurfaceMesh> meshes;
    std::string order;
    for (const Shown& s : shown) {
      const std::string name = s.config->at("name").get<std::string>();
      const std::optional<fs::path> t1 = t1_file(dir / "runs" / name);
      if (!t1) {
        fig.notes.push_back(name + ": no T1 in its run folder: not pictured");
        continue;
      }
      meshes.push_back(read_mesh(*t1));
      if (reference && reference->num_vertices() == meshes.back().num_vertices()) {
        // The error the ranking uses: T1 moved by its mean offset to the reference.
        Eigen::MatrixX3d V = meshes.back().V;
        const Eigen::RowVector3d offset = (V - reference->V).colwise().mean();
        V.rowwise() -= offset;
        QualityMap m = reference_error_map(V, reference->V);
        m.title = "Error, offset removed / diagonal";
        maps.push_back(m);
      }
      vtk::RenderPanel panel;
      panel.title = "#" + std::to_string(s.config->at("rank").get<int>()) + ": " + s.config->at("label").get<std::string>();
      order += (order.empty() ? "" : ", ") + std::string(order.empty() ? "left" : panels.size() == 1 ? "middle" : "right") +
               " " + s.why + " (#" + std::to_string(s.config->at("rank").get<int>()) + ")";
      panels.push_back(panel);
    }
    if (!panels.empty()) {
      const bool coloured = maps.size() == meshes.size();
      ScalarRange range{0.0, 0.0};
      for (const QualityMap& m : maps) range.max = std::max(range.max, m.range.max);
      if (!(range.max > 0)) range.max = 1.0;
      for (std::size_t k = 0; k < panels.size(); ++k) {
        auto pd = vtk::to_polydata(meshes[k]);
        vtk::RenderItem item{pd};
        if (coloured) {
          QualityMap m = maps[k];
          m.range = range;
          vtk::attach_map(pd, m);
          item.scalars = m.name;
        }
        panels[k].items.push_back(item);
      }
      vtk::RenderOptions ro;
      ro.width = kPanelWidth;
      ro.height = kPanelHeight;
      ro.font_scale = kPanelFont;
      ro.view = view;
      ro.zoom = 1.0;
      ro.shift_up = coloured ? 0.08 : 0.0;
      ro.scalar_bar = coloured;
      const fs::path path = images_dir / "t1_ranked.png";
      vtk::render_to_png(panels, ro, path);
      if (panels.size() == 2) order.replace(order.find("middle"), 6, "right");
      std::string caption =
          "T1 of the recommended configuration, of the one with the lowest error of the grid (when another) and of "
          "the last-ranked one that ran (" + order + "), from one camera (the principal view of T0, as in cagex report)";
      caption += coloured ? ", coloured by the error to the reference with the mean offset removed (what the "
                            "ranking uses), over the reference's bounding-box diagonal, on one range."
                          : ".";
      fig.models = picture_file(images_dir, path, "T1 of the ranked configurations");
      fig.models_caption = caption;
      ++fig.count;
    }
  }

  // ---- The ranking as a bar chart: the ranking measure per rank, the bars of
  // configurations with problems in another colour; with a reference the raw
  // RMS error as points above them (the mean offset between them).
  if (!ran.empty()) {
    auto table = vtkSmartPointer<vtkTable>::New();
    auto x = vtkSmartPointer<vtkDoubleArray>::New();
    x->SetName("rank");
    auto clean = vtkSmartPointer<vtkDoubleArray>::New();
    clean->SetName("no problems");
    auto problems = vtkSmartPointer<vtkDoubleArray>::New();
    problems->SetName("folded faces, cage self-intersection or points outside");
    auto raw = vtkSmartPointer<vtkDoubleArray>::New();
    raw->SetName("raw RMS error (offset kept)");
    double top = 0;
    for (const json* c : ran) {
      const double v = c->at(measure).get<double>();
      const bool ok = c->at("problems").get<int>() == 0;
      x->InsertNextValue(c->at("rank").get<int>());
      clean->InsertNextValue(ok ? v : 0.0);
      problems->InsertNextValue(ok ? 0.0 : v);
      top = std::max(top, v);
      if (by_error) {
        raw->InsertNextValue(c->at("error_rms").get<double>());
        top = std::max(top, c->at("error_rms").get<double>());
      }
    }
    table->AddColumn(x);
    table->AddColumn(clean);
    table->AddColumn(problems);
    if (by_error) table->AddColumn(raw);
    if (!(top > 0)) top = 1;

    const OffscreenChart off =
        offscreen_chart(kChartWidth, kChartHeight,
                        by_error ? "Ranking: error to the reference, mean offset removed (bars) and raw (diamonds)"
                                 : "Ranking: cross-validated fit residual");
    vtkContextView* view = off.view;
    vtkRenderWindow* window = view->GetRenderWindow();
    vtkChartXY* chart = off.chart;
    chart->SetBarWidthFraction(0.8f);
    // One bar series, stacked from the two columns (one of them is 0 for
    // every rank), so each bar stands on its rank's tick.
    auto* bar = vtkPlotBar::SafeDownCast(chart->AddPlot(vtkChart::BAR));
    bar->SetInputData(table, 0, 1);
    bar->SetInputArray(2, problems->GetName());
    auto colours = vtkSmartPointer<vtkColorSeries>::New();
    colours->ClearColors();
    colours->AddColor(vtkColor3ub(0, 114, 178));
    colours->AddColor(vtkColor3ub(213, 94, 0));
    bar->SetColorSeries(colours);
    if (by_error) {
      vtkPlot* points = chart->AddPlot(vtkChart::POINTS);
      points->SetInputData(table, 0, 3);
      points->SetColor(0, 0, 0, 255);
      points->SetWidth(2.0);
      if (auto* pp = vtkPlotPoints::SafeDownCast(points)) pp->SetMarkerStyle(vtkPlotPoints::DIAMOND);
    }
    chart->SetShowLegend(true);
    style_text(chart->GetLegend()->GetLabelProperties(), 22);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::LEFT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    vtkAxis* ax = chart->GetAxis(vtkAxis::BOTTOM);
    vtkAxis* ay = chart->GetAxis(vtkAxis::LEFT);
    ax->SetTitle("rank (1 = recommended)");
    ay->SetTitle(by_error ? "RMS error / reference diagonal" : "CV residual / S1 diagonal");
    for (vtkAxis* a : {ax, ay}) {
      style_text(a->GetTitleProperties(), 24);
      style_text(a->GetLabelProperties(), 22);
      a->SetGridVisible(false);
    }
    ax->SetBehavior(vtkAxis::FIXED);
    ax->SetRange(0.4, static_cast<double>(ran.back()->at("rank").get<int>()) + 0.6);
    if (ran.size() <= 30) {
      // One tick per rank.
      auto positions = vtkSmartPointer<vtkDoubleArray>::New();
      auto labels = vtkSmartPointer<vtkStringArray>::New();
      for (const json* c : ran) {
        positions->InsertNextValue(c->at("rank").get<int>());
        labels->InsertNextValue(std::to_string(c->at("rank").get<int>()));
      }
      ax->SetCustomTickPositions(positions, labels);
    }
    ay->SetBehavior(vtkAxis::FIXED);
    ay->SetRange(0.0, top * 1.45);  // room for the legend above the bars
    const fs::path path = images_dir / "ranking_chart.png";
    vtk::write_png(vtk::capture_window(window), path);
    window->Finalize();
    fig.chart = picture_file(images_dir, path, "the ranking as a bar chart");
    fig.chart_caption =
        std::string("Each configuration that ran, by rank: ") +
        (by_error ? "its error to the reference with the mean offset removed (bars: the ranking's measure) and "
                    "its raw RMS error (diamonds); the gap between them is the mean offset. "
                  : "its cross-validated fit residual (the ranking's measure without a reference). ") +
        "Blue: no problems; orange: folded faces of T1, a self-intersecting deformed cage or points outside "
        "(ranked after every configuration without).";
    ++fig.count;
  }
  return fig;
}

}  // namespace cagex::reporting
