#include "mapper_display.h"

#include "mapper_view.h"

#include "vfray/error.h"

#include <vtkFloatArray.h>
#include <vtkOpenGLQuadHelper.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkShaderProgram.h>
#include <vtkTextureObject.h>
#include <vtk_glew.h>

namespace vtkvfray
{
namespace
{

// The quad covers the viewport vertically and the image's width (at least the
// viewport's) horizontally, centred: quadScale is the image's extent over the
// viewport's. Texture coordinates 0 and 1 are the image's edges, so texel centres fall
// where their rays were cast.
const char* kVertexShader = "//VTK::System::Dec\n"
                            "in vec4 ndCoordIn;\n"
                            "in vec2 texCoordIn;\n"
                            "uniform vec2 quadScale;\n"
                            "uniform float depth;\n"
                            "out vec2 texCoord;\n"
                            "void main()\n"
                            "{\n"
                            "  gl_Position = vec4(ndCoordIn.xy * quadScale, depth, 1.0);\n"
                            "  texCoord = texCoordIn;\n"
                            "}\n";

const char* kFragmentShader = "//VTK::System::Dec\n"
                              "//VTK::Output::Dec\n"
                              "in vec2 texCoord;\n"
                              "uniform sampler2D image;\n"
                              "void main()\n"
                              "{\n"
                              "  gl_FragData[0] = texture(image, texCoord);\n"
                              "}\n";

} // namespace

bool readDepth(vtkRenderer* ren, const int viewport[2], const int origin[2], vtkFloatArray* depth)
{
  vtkOpenGLRenderWindow* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win)
    return false;
  const int W = viewport[0], H = viewport[1];
  vtkOpenGLState* state = win->GetState();
  unsigned int drawBinding = 0, drawBuffer = 0;
  state->GetCurrentDrawFramebufferState(drawBinding, drawBuffer);
  GLint samples = 0;
  glGetIntegerv(GL_SAMPLES, &samples);
  if (samples > 0)
    return win->GetZbufferData(origin[0], origin[1], origin[0] + W - 1, origin[1] + H - 1, depth) &&
      depth->GetNumberOfTuples() == vtkIdType(W) * H;
  // vtkRenderWindow::GetZbufferData reads the window's own framebuffer, which a render
  // pass drawing into a framebuffer of its own has not touched: read the one drawn to,
  // at the viewport it has set for this renderer.
  int gl[4] = { 0, 0, 0, 0 };
  state->vtkglGetIntegerv(GL_VIEWPORT, gl);
  const int x = gl[2] == W && gl[3] == H ? gl[0] : origin[0];
  const int y = gl[2] == W && gl[3] == H ? gl[1] : origin[1];
  depth->SetNumberOfComponents(1);
  depth->SetNumberOfTuples(vtkIdType(W) * H);
  int alignment = 4;
  state->vtkglGetIntegerv(GL_PACK_ALIGNMENT, &alignment);
  state->vtkglPixelStorei(GL_PACK_ALIGNMENT, 1); // rows of W floats, unpadded
  state->PushReadFramebufferBinding();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawBinding);
  while (glGetError() != GL_NO_ERROR)
  {
  }
  glReadPixels(x, y, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth->GetPointer(0));
  const bool ok = glGetError() == GL_NO_ERROR;
  state->PopReadFramebufferBinding();
  state->vtkglPixelStorei(GL_PACK_ALIGNMENT, alignment);
  return ok;
}

ImageDisplay::ImageDisplay() = default;

ImageDisplay::~ImageDisplay() = default;

void ImageDisplay::draw(vtkRenderer* ren, const View& view, const float* rgba, double depth)
{
  vtkOpenGLRenderWindow* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win)
    throw vfray::Error("the render window is not an OpenGL render window");
  // The quad's vertex array belongs to the context it was made in.
  if (this->Quad && (this->Context != win || !this->Quad->Program))
    this->Quad.reset();
  this->Context = win;

  const int w = view.camera.width, h = view.camera.height;
  const int W = view.viewport[0], H = view.viewport[1];
  if (!this->Texture)
  {
    this->Texture = vtkSmartPointer<vtkTextureObject>::New();
    this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
    this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  }
  this->Texture->SetContext(win);
  // One texel per pixel: each pixel centre samples its texel's centre, which nearest
  // filtering returns as it is. A smaller (or larger) image is filtered.
  const int filter = w == W && h == H ? vtkTextureObject::Nearest : vtkTextureObject::Linear;
  this->Texture->SetMinificationFilter(filter);
  this->Texture->SetMagnificationFilter(filter);
  // A float texture: the framebuffer's rounding is the only one.
  if (!this->Texture->Create2DFromRaw(unsigned(w), unsigned(h), 4, VTK_FLOAT, const_cast<float*>(rgba)))
    throw vfray::Error("the image could not be made a float texture");

  vtkOpenGLState* state = win->GetState();
  vtkOpenGLState::ScopedglEnableDisable blendSaved(state, GL_BLEND);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFuncSaved(state);
  vtkOpenGLState::ScopedglDepthMask depthMaskSaved(state);
  state->vtkglEnable(GL_BLEND);
  // Premultiplied colour over what is there, and alpha the same way, so the
  // framebuffer's alpha is the opacity of the composite.
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  // Tested against the depth buffer (geometry in front of the volume hides it), never
  // written: the volume has no single depth.
  state->vtkglDepthMask(GL_FALSE);

  if (!this->Quad)
    this->Quad = std::make_unique<vtkOpenGLQuadHelper>(win, kVertexShader, kFragmentShader, "");
  else
    win->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  vtkShaderProgram* program = this->Quad->Program;
  if (!program)
    throw vfray::Error("the display shader could not be compiled");

  this->Texture->Activate();
  program->SetUniformi("image", this->Texture->GetTextureUnit());
  const float scale[2] = { float(w * view.pitch / W), float(h * view.pitch / H) };
  program->SetUniform2f("quadScale", scale);
  program->SetUniformf("depth", float(depth));
  this->Quad->Render();
  this->Texture->Deactivate();
}

void ImageDisplay::releaseGraphicsResources(vtkWindow* win)
{
  this->Quad.reset();
  if (this->Texture)
    this->Texture->ReleaseGraphicsResources(win);
}

} // namespace vtkvfray
