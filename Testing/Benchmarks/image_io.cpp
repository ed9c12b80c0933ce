#include "image_io.h"

#include "vfray/error.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace vfray
{

void writeImage(const std::string& path, const Image& image)
{
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::ofstream out(path, std::ios::binary);
  if (!out)
    throw Error("cannot write '" + path + "'");
  const int W = image.width, H = image.height;
  if (ext == ".ppm")
  {
    out << "P6\n" << W << " " << H << "\n255\n";
    for (int j = H - 1; j >= 0; --j) // PPM rows run top to bottom
      for (int i = 0; i < W; ++i)
      {
        const glm::vec4& c = image.rgba[std::size_t(j) * W + i];
        for (int k = 0; k < 3; ++k)
          out.put(char(int(std::clamp(c[k], 0.0f, 1.0f) * 255.0f + 0.5f)));
      }
  }
  else if (ext == ".pfm")
  {
    out << "PF\n" << W << " " << H << "\n-1.0\n"; // rows bottom to top, little-endian
    for (const glm::vec4& c : image.rgba)
      out.write(reinterpret_cast<const char*>(&c), 3 * sizeof(float));
  }
  else
    throw Error("image '" + path + "': use .ppm or .pfm");
  if (!out)
    throw Error("write to '" + path + "' failed");
}

} // namespace vfray
