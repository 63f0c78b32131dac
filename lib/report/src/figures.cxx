// The report's pictures: the stage figures (lib/vtk's run screenshots, one
// camera for all), every colour map on one range shared by the runs, and a
// histogram of each measure drawn by VTK's charts (vtkChartXY, vtkPlotBar).
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkPen.h>
#include <vtkPlotBar.h>
#include <vtkPlotLine.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include "cagex/mesh/error.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/render.h"
#include "cagex/vtk/screenshots.h"
#include "report_model.h"

namespace fs = std::filesystem;

namespace cagex::reporting {

namespace {
// Width and height from a PNG's IHDR chunk.
std::pair<int, int> png_size(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), sizeof b);
  if (!in) throw Error(ErrorKind::IoError, path.string() + ": not a PNG that can be read back");
  auto be = [&](int o) { return (b[o] << 24) | (b[o + 1] << 16) | (b[o + 2] << 8) | b[o + 3]; };
  return {be(16), be(20)};
}
}  // namespace

Picture picture_file(const fs::path& images_dir, const fs::path& file, const std::string& alt) {
  Picture p;
  p.file = file.lexically_relative(images_dir).generic_string();
  p.alt = alt;
  std::tie(p.width, p.height) = png_size(file);
  return p;
}

void style_text(vtkTextProperty* t, int size) {
  t->SetFontSize(size);
  t->SetColor(0.1, 0.1, 0.1);
  t->BoldOff();
  t->ItalicOff();
  t->ShadowOff();
}

OffscreenChart offscreen_chart(int width, int height, const std::string& title) {
  OffscreenChart c;
  c.view = vtkSmartPointer<vtkContextView>::New();
  vtkRenderWindow* window = c.view->GetRenderWindow();
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  c.view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  c.view->GetScene()->AddItem(chart);
  c.chart = chart;
  chart->SetTitle(title);
  style_text(chart->GetTitleProperties(), 30);
  return c;
}

namespace {

// Pixel sizes: the pictures are drawn at about twice the size they are shown
// at, with fonts scaled to match, so that they stay sharp in the PDF.
constexpr int kStageWidth = 640, kStageHeight = 480;
constexpr double kStageFont = 1.6;
constexpr int kMapWidth = 900, kMapHeight = 700;
constexpr double kMapFont = 2.2;
constexpr int kHistogramWidth = 900, kHistogramHeight = 700;
constexpr int kBins = 40;

// Colours of the runs' bars (Okabe-Ito: told apart in colour-blind vision too).
const std::array<std::array<unsigned char, 3>, 6> kRunColours = {
    {{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {204, 121, 167}, {86, 180, 233}, {213, 94, 0}}};


// The histogram of one measure over the shared range (values beyond it are
// counted in the end bins), one bar series per run; with one run, the mean,
// median, 95th percentile and max as vertical lines (a line beyond the range
// stands at its end, its legend says the value).
void write_histogram(const std::string& title, const std::string& unit, const ScalarRange& range,
                     const std::vector<const MapData*>& maps,
                     const std::vector<std::string>& labels, const fs::path& path) {
  vtk::require_display();
  const double lo = range.min, hi = range.max, width = (hi - lo) / kBins;
  auto table = vtkSmartPointer<vtkTable>::New();
  auto x = vtkSmartPointer<vtkDoubleArray>::New();
  x->SetName("value");
  x->SetNumberOfTuples(kBins);
  for (int b = 0; b < kBins; ++b) x->SetValue(b, lo + (b + 0.5) * width);
  table->AddColumn(x);
  double top = 0;
  for (std::size_t r = 0; r < maps.size(); ++r) {
    auto c = vtkSmartPointer<vtkDoubleArray>::New();
    c->SetName(labels[r].c_str());
    c->SetNumberOfTuples(kBins);
    const std::vector<double> counts = histogram_counts(maps[r]->map.values, range, kBins);
    for (int b = 0; b < kBins; ++b) {
      c->SetValue(b, counts[b]);
      top = std::max(top, counts[b]);
    }
    table->AddColumn(c);
  }
  if (top <= 0) top = 1;

  const OffscreenChart off = offscreen_chart(kHistogramWidth, kHistogramHeight, title);
  vtkContextView* view = off.view;
  vtkRenderWindow* window = view->GetRenderWindow();
  vtkChartXY* chart = off.chart;
  chart->SetBarWidthFraction(maps.size() > 1 ? 0.9f : 0.95f);
  for (std::size_t r = 0; r < maps.size(); ++r) {
    vtkPlot* bar = chart->AddPlot(vtkChart::BAR);
    bar->SetInputData(table, 0, static_cast<vtkIdType>(r + 1));
    const auto& c = kRunColours[r % kRunColours.size()];
    bar->SetColor(c[0], c[1], c[2], 255);
    bar->SetLabel(labels[r]);
  }
  if (maps.size() == 1) {
    const Stats& s = maps[0]->stats;
    struct Line {
      const char* name;
      double value;
      std::array<unsigned char, 3> colour;
      int style;
    };
    const Line lines[] = {{"mean", s.mean, {213, 94, 0}, vtkPen::SOLID_LINE},
                          {"median", s.median, {0, 0, 0}, vtkPen::DASH_LINE},
                          {"95th percentile", s.p95, {204, 121, 167}, vtkPen::DOT_LINE},
                          {"max", s.max, {0, 158, 115}, vtkPen::DASH_DOT_LINE}};
    for (const Line& l : lines) {
      auto t = vtkSmartPointer<vtkTable>::New();
      auto lx = vtkSmartPointer<vtkDoubleArray>::New(), ly = vtkSmartPointer<vtkDoubleArray>::New();
      lx->SetName("x");
      ly->SetName("y");
      const double at = std::clamp(l.value, lo, hi);
      lx->InsertNextValue(at);
      lx->InsertNextValue(at);
      ly->InsertNextValue(0.0);
      ly->InsertNextValue(top * 1.05);
      t->AddColumn(lx);
      t->AddColumn(ly);
      vtkPlot* line = chart->AddPlot(vtkChart::LINE);
      line->SetInputData(t, 0, 1);
      line->SetColor(l.colour[0], l.colour[1], l.colour[2], 255);
      line->SetWidth(3.0);
      line->GetPen()->SetLineType(l.style);
      std::string label = std::string(l.name) + " " + format_number(l.value);
      if (l.value < lo || l.value > hi) label += " (beyond the range)";
      line->SetLabel(label);
    }
  }
  chart->SetShowLegend(true);
  style_text(chart->GetLegend()->GetLabelProperties(), 22);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  vtkAxis* ax = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* ay = chart->GetAxis(vtkAxis::LEFT);
  ax->SetTitle(unit + " (values beyond the range in the end bins)");
  ay->SetTitle(maps[0]->map.association == Association::Face ? "faces" : "vertices");
  for (vtkAxis* a : {ax, ay}) {
    style_text(a->GetTitleProperties(), 24);
    style_text(a->GetLabelProperties(), 22);
    a->SetGridVisible(false);
  }
  ax->SetBehavior(vtkAxis::FIXED);
  ax->SetRange(lo, hi);
  ay->SetBehavior(vtkAxis::FIXED);
  ay->SetRange(0.0, top * 1.55);  // room for the legend above the bars
  ax->SetNotation(std::max(std::abs(lo), std::abs(hi)) < 0.01 ? vtkAxis::SCIENTIFIC_NOTATION
                                                              : vtkAxis::STANDARD_NOTATION);
  ax->SetPrecision(2);
  vtk::write_png(vtk::capture_window(window), path);
  window->Finalize();
}

// One range for a map over every run: the widest of the runs' suggested ranges.
ScalarRange shared_range(const std::vector<const MapData*>& maps) {
  ScalarRange r = maps.front()->map.range;
  for (const MapData* m : maps) {
    r.min = std::min(r.min, m->map.range.min);
    r.max = std::max(r.max, m->map.range.max);
  }
  if (maps.front()->map.range_kind == RangeKind::Symmetric) {
    const double a = std::max(std::abs(r.min), std::abs(r.max));
    r = {-a, a};
  }
  return r;
}

}  // namespace

Figures render_figures(std::vector<RunData>& runs, const fs::path& images_dir,
                       const ReportOptions& options, Progress* progress) {
  vtk::require_display();
  Figures fig;
  // One camera for every picture of every run: the principal view of the
  // first run's T0 (everything is in T0's frame), else of its result.
  std::optional<vtk::ViewFrame> view;
  for (const RunData& r : runs) {
    if (r.t0)
      view = vtk::principal_view(r.t0->V);
    else if (r.result)
      view = vtk::principal_view(r.result->V);
    if (view) break;
  }
  std::size_t steps = runs.size();
  for (const std::string& name : kMapOrder) (void)name, steps += 1;
  std::size_t done = 0;
  auto tick = [&] {
    ++done;
    report(progress, "report: pictures", static_cast<double>(done) / steps);
    check_cancelled(progress, "report");
  };
  report(progress, "report: pictures", 0.0);

  const char* stage_names[] = {"sources", "target_cage", "transfer", "optimized", "frames"};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    vtk::ScreenshotOptions o;
    o.width = kStageWidth;
    o.height = kStageHeight;
    o.font_scale = kStageFont;
    o.zoom = 1.1;        // the models larger than in `cagex render`'s figures,
    o.shift_up = -0.05;  // clear of the titles
    o.edges = options.edges;
    o.max_frames = options.max_frames;
    o.view = view;
    o.colour_maps = false;
    o.output_dir = images_dir / ("run" + std::to_string(k));
    const std::vector<fs::path> written = vtk::write_run_screenshots(runs[k].dir, o);
    std::vector<std::pair<std::string, Picture>> stages;
    for (const char* name : stage_names)
      for (const fs::path& p : written)
        if (p.stem() == name)
          stages.emplace_back(name, picture_file(images_dir, p, runs[k].label + ": " + name));
    fig.count += static_cast<int>(stages.size());
    fig.stages.push_back(std::move(stages));
    tick();
  }

  std::vector<std::string> labels;
  for (const RunData& r : runs) labels.push_back(r.label);
  for (const std::string& name : kMapOrder) {
    std::vector<const MapData*> present;
    std::vector<std::string> present_labels;
    std::vector<int> index(runs.size(), -1);
    for (std::size_t k = 0; k < runs.size(); ++k)
      for (const MapData& m : runs[k].maps)
        if (m.map.name == name) {
          index[k] = static_cast<int>(present.size());
          present.push_back(&m);
          present_labels.push_back(runs[k].label);
        }
    if (present.empty()) {
      tick();
      continue;
    }
    const ScalarRange range = shared_range(present);
    fig.ranges.emplace_back(name, range);
    std::vector<Picture> pictures(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (index[k] < 0) continue;
      QualityMap m = present[index[k]]->map;
      m.range = range;
      auto pd = vtk::to_polydata(*runs[k].result);
      vtk::attach_map(pd, m);
      vtk::RenderItem item{pd, m.name};
      item.edges = options.edges;
      vtk::RenderOptions ro;
      ro.width = kMapWidth;
      ro.height = kMapHeight;
      ro.font_scale = kMapFont;
      ro.view = view;
      ro.zoom = 1.1;       // a single mesh fills the picture,
      ro.shift_up = 0.09;  // above the scalar bar
      ro.title = runs.size() > 1 ? runs[k].label + ": " + runs[k].result_name : runs[k].result_name;
      const fs::path path = images_dir / ("run" + std::to_string(k)) / ("map_" + name + ".png");
      vtk::render_to_png({{{item}, ""}}, ro, path);
      pictures[k] = picture_file(images_dir, path, runs[k].label + ": " + m.title);
      ++fig.count;
    }
    fig.maps.emplace_back(name, pictures);
    if (name != "inverted") {
      const fs::path path = images_dir / ("histogram_" + name + ".png");
      write_histogram(present.front()->map.title, present.front()->map.title, range, present,
                      present_labels, path);
      fig.histograms.emplace_back(
          name, picture_file(images_dir, path, "histogram of " + present.front()->map.title));
      ++fig.count;
    }
    tick();
  }
  return fig;
}

}  // namespace cagex::reporting
