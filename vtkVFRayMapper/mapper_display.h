// What vtkVFRayMapper exchanges with the current framebuffer (the window's, or that of a
// render pass such as ParaView's compositing): the depth it reads, the precision of its
// colour, and its premultiplied image (float, or 8-bit where the framebuffer holds no
// more; on the host, or in a pixel buffer of the window's context), drawn as a quad over the renderer's viewport with
// texel centres where their rays were cast (mapper_view.h). Not part of the public API.
#pragma once

#include <vtkSmartPointer.h>
#include <vtkTextureObject.h>

#include <cstdint>
#include <memory>

class vtkFloatArray;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkWindow;

namespace vtkvfray
{

struct View;

/// The depth buffer (window depth in [0, 1]) of the renderer's viewport (size
/// `viewport`, at `origin` in the window) in the framebuffer being drawn to; false if it
/// cannot be read. A multisampled one is read, resolved, from the window.
bool readDepth(vtkRenderer* ren, const int viewport[2], const int origin[2], vtkFloatArray* depth);

/// Whether a prop of the renderer may have drawn opaque geometry into the depth buffer:
/// one that is visible and not a volume, a 2D overlay or an actor without opaque
/// geometry. Where none may, the depth buffer holds no surface to stop rays at, and its
/// read back, the largest part of a GPU frame beside the rays, is left out.
bool mayDrawOpaqueGeometry(vtkRenderer* ren);

/// Whether the framebuffer being drawn to (its draw buffer 0) stores colour in at most 8
/// unsigned normalized, linear bits a channel (RGBA8, RGB8, ...), where the image rounded
/// to 8 bits shows as the float image does over black, exactly. False for float,
/// 10-bit, 16-bit or sRGB buffers, without an OpenGL render window, or where OpenGL cannot
/// say.
bool drawsToEightBits(vtkRenderer* ren);

class ImageDisplay
{
public:
  ImageDisplay();
  ~ImageDisplay();
  ImageDisplay(const ImageDisplay&) = delete;
  ImageDisplay& operator=(const ImageDisplay&) = delete;

  /// Composites the view's image (w x h premultiplied RGBA floats, row 0 at the bottom)
  /// over the current framebuffer in the renderer's viewport (blend ONE,
  /// ONE_MINUS_SRC_ALPHA), at normalized depth `depth` in [-1, 1], tested against the
  /// depth buffer and not written to it. With one texel per pixel every pixel gets
  /// exactly its ray; a smaller image is magnified bilinearly. The OpenGL state it
  /// changes is restored. Throws vfray::Error without an OpenGL render window.
  void draw(vtkRenderer* ren, const View& view, const float* rgba, double depth);
  /// The same from the image in 8 bits a channel (4 bytes R, G, B, A a pixel), an RGBA8
  /// texture.
  void draw(vtkRenderer* ren, const View& view, const std::uint8_t* rgba8, double depth);
  /// The same from 8-bit pixels in an OpenGL pixel buffer of the window's context (the
  /// image kept on the GPU, mapper_interop.h): the texture is made from it on the GPU.
  void drawFromPixelBuffer(vtkRenderer* ren, const View& view, unsigned int pixelBuffer, double depth);

  void releaseGraphicsResources(vtkWindow* win);

private:
  /// `pixels`: 4 values of `vtkType` (VTK_FLOAT or VTK_UNSIGNED_CHAR) a texel; with a
  /// `pixelBuffer`, their offset in it.
  void drawPixels(
    vtkRenderer* ren, const View& view, const void* pixels, int vtkType, double depth, unsigned int pixelBuffer = 0);

  vtkOpenGLRenderWindow* Context = nullptr; ///< where Quad was made
  vtkSmartPointer<vtkTextureObject> Texture;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
};

} // namespace vtkvfray
