// write_crushed_shell OUTDIR: the crushed shell (crushed_shell.h) for the ParaView tests,
// which read it rather than build it again: crushed_shell.vtu (its hexahedra and point
// arrays), crushed_shell.json (the rainbow's opacity and unit distance, the window's
// size, each array's range, each view and its images) and, per array and view,
// crushed_shell_ARRAY_viewK.png, the reference renderer's window over black rounded to 8
// bits, and per view crushed_shell_overlap_viewK.png, white where the reference found
// the ray crossing overlapping cells.
#include "crushed_shell.h"

#include <vtkImageData.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <fstream>
#include <string>

using namespace mapper_test;

int main(int argc, char* argv[])
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: write_crushed_shell OUTDIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  auto grid = CrushedShell().grid();
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName((dir + "/crushed_shell.vtu").c_str());
  if (!writer->Write())
    return 1;

  const int n = kCrushedShellSize;
  // An 8-bit RGB image of n x n pixels, row 0 at the bottom, from RGB values in [0, 1].
  auto writePNG = [&](const std::string& name, auto value) {
    vtkNew<vtkImageData> image;
    image->SetDimensions(n, n, 1);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* rgb = static_cast<unsigned char*>(image->GetScalarPointer());
    for (std::size_t p = 0; p < std::size_t(n) * n; ++p)
      for (int k = 0; k < 3; ++k)
        rgb[3 * p + k] = static_cast<unsigned char>(std::lround(std::clamp(value(p, k), 0.0, 1.0) * 255.0));
    vtkNew<vtkPNGWriter> png;
    png->SetInputData(image);
    png->SetFileName((dir + "/" + name).c_str());
    png->Write();
  };
  std::ofstream json(dir + "/crushed_shell.json");
  json.precision(17);
  json << "{\n \"opacity\": " << kCrushedShellOpacity << ",\n \"unit_distance\": " << kCrushedShellUnitDistance
       << ",\n \"size\": " << n << ",\n \"arrays\": {";
  std::vector<std::string> views(kCrushedShellViews.size());
  const char* arrays[] = { "von_mises", "linear" };
  for (const char* array : arrays)
  {
    vtkNew<vtkUnstructuredGrid> copy;
    copy->ShallowCopy(grid);
    copy->GetPointData()->SetActiveScalars(array);
    vtkNew<vtkDataSetTriangleFilter> split;
    split->SetInputData(copy);
    split->TetrahedraOnlyOn();
    split->Update();
    vfray::Scene scene;
    scene.mesh = hostMesh(split->GetOutput());
    scene.tf = crushedShellTF(copy);
    auto property = propertyOf(scene.tf);
    double range[2];
    copy->GetPointData()->GetScalars()->GetRange(range);
    json << (array == arrays[0] ? "" : ",") << "\n  \"" << array << "\": [" << range[0] << ", " << range[1] << "]";
    for (std::size_t v = 0; v < kCrushedShellViews.size(); ++v)
    {
      Stage st(copy, property, n, n);
      st.orbit(kCrushedShellViews[v][0], kCrushedShellViews[v][1]);
      scene.camera = cameraOf(st.renderer, n, n);
      const vfref::Image ref = vfref::render(scene);
      const std::string name = "crushed_shell_" + std::string(array) + "_view" + std::to_string(v) + ".png";
      writePNG(name, [&](std::size_t p, int k) { return ref.rgba[4 * p + k]; });
      views[v] += std::string(views[v].empty() ? "" : ", ") + "\"" + array + "\": \"" + name + "\"";
      if (array == arrays[0])
      {
        // White where the reference found the pixel's ray crossing overlapping cells.
        const std::string mask = "crushed_shell_overlap_view" + std::to_string(v) + ".png";
        writePNG(mask, [&](std::size_t p, int) { return ref.overlaps[p] > 0 ? 1.0 : 0.0; });
        views[v] += ", \"overlap\": \"" + mask + "\"";
      }
      std::printf(
        "%s, view %zu (%g, %g): %s\n", array, v, kCrushedShellViews[v][0], kCrushedShellViews[v][1], name.c_str());
    }
  }
  json << "\n },\n \"views\": [";
  for (std::size_t v = 0; v < kCrushedShellViews.size(); ++v)
    json << (v ? "," : "") << "\n  {\"azimuth\": " << kCrushedShellViews[v][0]
         << ", \"elevation\": " << kCrushedShellViews[v][1] << ", " << views[v] << "}";
  json << "\n ]\n}\n";
  return json ? 0 : 1;
}
