// examples_preview OUTDIR [EXAMPLES_DIR]
// Renders every bundled example (resources/examples/*.obj) to OUTDIR/<name>.png
// and all of them on one contact sheet, OUTDIR/preview.png. Needs an X display
// (scripts/with-display.sh examples_preview OUTDIR). Exits non-zero when a file
// cannot be read or a picture is (nearly) empty, i.e. the creature is not in view.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCoordinate.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPNGWriter.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>
#include <vtkWindowToImageFilter.h>

namespace fs = std::filesystem;

namespace {

const double kBackground[3] = {1.0, 1.0, 1.0};

struct Example {
  std::string file;
  std::string label;
};

const std::vector<Example> kExamples = {
    {"quadruped-rest.obj", "S0 quadruped rest"},
    {"quadruped-gallop.obj", "S1 quadruped gallop"},
    {"longneck-rest.obj", "T0 longneck rest"},
    {"longneck-gallop-reference.obj", "T_ref longneck gallop"},
    {"longneck-quad-rest.obj", "longneck quad rest"},
    {"longneck-quad-gallop-reference.obj", "longneck quad gallop ref"},
    {"longneck-open-rest.obj", "longneck open rest"},
    {"longneck-open-gallop-reference.obj", "longneck open gallop ref"},
};

// One renderer showing one mesh: a 3/4 view from the creature's left side.
// Edges are drawn so that quads and the opening are visible.
vtkSmartPointer<vtkRenderer> make_renderer(vtkPolyData* mesh, const std::string& label, bool edges) {
  vtkNew<vtkPolyDataNormals> normals;  // smooth shading
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOff();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(normals->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.80, 0.62, 0.42);
  actor->GetProperty()->SetSpecular(0.2);
  if (edges) {
    actor->GetProperty()->EdgeVisibilityOn();
    actor->GetProperty()->SetEdgeColor(0.35, 0.25, 0.15);
    actor->GetProperty()->SetLineWidth(0.5);
  }
  // Back faces in blue: an inside-out patch or the inside seen through the opening.
  vtkNew<vtkProperty> back;
  back->SetColor(0.3, 0.4, 0.9);
  actor->SetBackfaceProperty(back);

  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->AddActor(actor);
  renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  vtkCamera* camera = renderer->GetActiveCamera();
  double b[6];
  mesh->GetBounds(b);
  const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0] + 1.6, c[1] + 0.9, c[2] + 4.0);  // left side, slightly front and above
  camera->SetViewUp(0, 1, 0);
  renderer->ResetCamera();
  camera->Zoom(1.25);

  vtkNew<vtkTextActor> text;
  text->SetInput(label.c_str());
  text->GetTextProperty()->SetFontSize(16);
  text->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  text->SetPosition(0.03, 0.03);
  renderer->AddActor2D(text);
  return renderer;
}

// Fraction of pixels in [x0, x1) x [y0, y1) that differ from the background.
double coverage(vtkImageData* image, int x0, int y0, int x1, int y1) {
  auto* rgb = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  int dims[3];
  image->GetDimensions(dims);
  const int nc = rgb->GetNumberOfComponents();
  long hit = 0, total = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++total) {
      const unsigned char* p = rgb->GetPointer(static_cast<vtkIdType>(nc) * (x + dims[0] * y));
      if (p[0] < 240 || p[1] < 240 || p[2] < 240) ++hit;
    }
  return total ? static_cast<double>(hit) / total : 0.0;
}

bool save(vtkRenderWindow* window, const fs::path& path, vtkSmartPointer<vtkImageData>* image) {
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.string().c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  *image = vtkSmartPointer<vtkImageData>::New();
  (*image)->DeepCopy(grab->GetOutput());
  return fs::exists(path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: examples_preview OUTDIR [EXAMPLES_DIR]\n");
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path dir = argc > 2 ? fs::path(argv[2]) : fs::path(CAGEX_EXAMPLES_DIR);
  fs::create_directories(out);

  std::vector<vtkSmartPointer<vtkPolyData>> meshes;
  for (const Example& e : kExamples) {
    const fs::path path = dir / e.file;
    if (!fs::exists(path)) {
      std::fprintf(stderr, "examples_preview: %s: file not found\n", path.string().c_str());
      return 1;
    }
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(path.string().c_str());
    reader->Update();
    if (reader->GetOutput()->GetNumberOfPolys() == 0) {
      std::fprintf(stderr, "examples_preview: %s: no faces read\n", path.string().c_str());
      return 1;
    }
    auto mesh = vtkSmartPointer<vtkPolyData>::New();
    mesh->DeepCopy(reader->GetOutput());
    meshes.push_back(mesh);
  }

  int failures = 0;
  const int single = 480;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetSize(single, single);
    window->SetMultiSamples(0);
    window->AddRenderer(make_renderer(meshes[i], kExamples[i].label, true));
    vtkSmartPointer<vtkImageData> image;
    const fs::path png = out / (fs::path(kExamples[i].file).stem().string() + ".png");
    if (!save(window, png, &image)) {
      std::fprintf(stderr, "examples_preview: %s: not written\n", png.string().c_str());
      ++failures;
      continue;
    }
    const double covered = coverage(image, 0, 0, single, single);
    std::printf("%s: %.1f%% of the picture is creature\n", png.string().c_str(), 100 * covered);
    if (covered < 0.05) {
      std::fprintf(stderr, "examples_preview: %s: the creature is not in view\n", png.string().c_str());
      ++failures;
    }
  }

  // Contact sheet: 4 columns x 2 rows.
  const int cols = 4, rows = 2, cell = 300;
  vtkNew<vtkRenderWindow> sheet;
  sheet->SetOffScreenRendering(1);
  sheet->SetSize(cols * cell, rows * cell);
  sheet->SetMultiSamples(0);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const int c = static_cast<int>(i) / rows, r = static_cast<int>(i) % rows;  // pairs in columns
    auto renderer = make_renderer(meshes[i], kExamples[i].label, i >= 4);
    renderer->SetViewport(double(c) / cols, 1.0 - double(r + 1) / rows, double(c + 1) / cols,
                          1.0 - double(r) / rows);
    sheet->AddRenderer(renderer);
  }
  vtkSmartPointer<vtkImageData> image;
  if (!save(sheet, out / "preview.png", &image)) ++failures;
  std::printf("%s written\n", (out / "preview.png").string().c_str());
  return failures == 0 ? 0 : 1;
}
