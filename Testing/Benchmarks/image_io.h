// Writes premultiplied RGBA images (composited over black) for viewing: 8-bit PPM, or
// float PFM for later error measurement.
#pragma once

#include "vfray/render_options.h"

#include <string>

namespace vfray
{
/// Picks the format from the extension (.ppm or .pfm); throws vfray::Error otherwise.
void writeImage(const std::string& path, const Image& image);
} // namespace vfray
