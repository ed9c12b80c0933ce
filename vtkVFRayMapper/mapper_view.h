// What vtkVFRayMapper reads from the scene each frame: the camera of the renderer in
// the volume's data coordinates, the Z-buffer as ray distances, and the volume
// property as a transfer function. Not part of the public API.
#pragma once

#include "vfray/camera.h"
#include "vfray/transfer_function.h"

#include <string>
#include <vector>

class vtkMatrix4x4;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;

namespace vtkvfray
{

/// The camera of a frame. The image is width x height square texels of `pitch` viewport
/// pixels over a viewport of viewport[0] x viewport[1] = W x H pixels: it spans the
/// viewport's height, and its width (at least W) is centred on the viewport. Ray (i, j)
/// goes through the centre of texel (i, j), viewport point (0.5 W + (i + 0.5 - 0.5 w)
/// pitch, (j + 0.5) pitch): at sample distance 1, the centre of viewport pixel (i, j).
struct View
{
  vfray::CameraDesc camera; ///< in the volume's data coordinates
  int viewport[2] = { 0, 0 };
  double pitch = 1.0; ///< viewport pixels per texel (H / h)
  double scale = 1.0; ///< world length per data length (the volume matrix's scale)
  /// Projection matrix entries (2,2), (2,3), (3,2), (3,3): normalized depth of a point
  /// at view depth d is (-p22 d + p23) / (-p32 d + p33).
  double p22 = 0, p23 = 0, p32 = 0, p33 = 0;
  std::vector<std::string> warnings; ///< camera features not supported
};

/// Image size for a viewport and sample distance: h = int(H / d) as VTK's ray caster
/// has it, and w the fewest square texels of H / h pixels that cover the viewport's
/// width; both at least 1. At d = 1, w x h = W x H.
void imageSize(const int viewport[2], float sampleDistance, int& w, int& h);

/// Whether the matrix (data to world) is a similarity: rotation, translation and a
/// uniform scale (returned) > 0, no reflection, no projective part.
bool isSimilarity(vtkMatrix4x4* m, double& scale);

/// The view of `ren` for `vol` with an image of w x h: in the volume's data coordinates
/// when its matrix is a similarity, else in world coordinates (the mapper then moves the
/// points into world coordinates itself).
View makeView(vtkRenderer* ren, vtkVolume* vol, int w, int h);

/// Per texel, the distance t along its ray (data coordinates) to the opaque geometry of
/// the Z-buffer `zbuf` (viewport-sized, window depth in [0, 1]); +infinity where the
/// depth is 1 (nothing drawn). False where no texel has geometry: rays then need no
/// depth at all (none to copy to a device, none to test).
bool zbufferToDepth(const View& view, const float* zbuf, std::vector<float>& depth);

/// The transfer function of component 0 of the property. `warnings` receives what is
/// approximated or ignored.
vfray::TransferFunction transferFunction(vtkVolumeProperty* property, double scale, std::vector<std::string>& warnings);

} // namespace vtkvfray
