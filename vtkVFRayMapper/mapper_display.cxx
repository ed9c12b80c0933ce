#include "mapper_display.h"

#include "mapper_view.h"
#include "vtk_compat.h"

#include "vfray/error.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkFloatArray.h>
#include <vtkOpenGLQuadHelper.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkOpenGLState.h>
#include <vtkPropCollection.h>
#include <vtkRenderer.h>
#include <vtkShaderProgram.h>
#include <vtkTextureObject.h>
#include <vtkVolume.h>

#include <string>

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
  // Earlier errors cleared (a bounded number: a lost context may report one for ever).
  for (int i = 0; i < 32 && glGetError() != GL_NO_ERROR; ++i)
  {
  }
  glReadPixels(x, y, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth->GetPointer(0));
  const bool ok = glGetError() == GL_NO_ERROR;
  state->PopReadFramebufferBinding();
  state->vtkglPixelStorei(GL_PACK_ALIGNMENT, alignment);
  return ok;
}

bool mayDrawOpaqueGeometry(vtkRenderer* ren)
{
  vtkPropCollection* props = ren->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* p = props->GetNextProp(it))
  {
    if (!p->GetVisibility() || vtkVolume::SafeDownCast(p) || vtkActor2D::SafeDownCast(p))
      continue;
    // Any other kind of prop (an assembly, a widget's representation) counts as opaque.
    vtkActor* actor = vtkActor::SafeDownCast(p);
    if (!actor || actor->HasOpaqueGeometry())
      return true;
  }
  return false;
}

bool drawsToEightBits(vtkRenderer* ren)
{
  if (!vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()))
    return false;
  // Asked of OpenGL, not of the window: a render pass may draw into a framebuffer of its
  // own (float, as ParaView's and the tests' vtkFramebufferPass can be).
  // Earlier errors cleared (a bounded number: a lost context may report one for ever).
  for (int i = 0; i < 32 && glGetError() != GL_NO_ERROR; ++i)
  {
  }
  GLint binding = 0, buffer = GL_NONE;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &binding);
  glGetIntegerv(GL_DRAW_BUFFER0, &buffer);
  GLenum attachment = GLenum(buffer);
  // The default framebuffer's buffers by the names this query takes.
  if (binding == 0 && (attachment == GL_BACK || attachment == GL_FRONT))
    attachment = attachment == GL_BACK ? GL_BACK_LEFT : GL_FRONT_LEFT;
  if (attachment == GL_NONE)
    return false;
  GLint type = GL_NONE, encoding = GL_NONE, bits[4] = { 0, 0, 0, 0 };
  const GLenum sizes[4] = { GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE, GL_FRAMEBUFFER_ATTACHMENT_GREEN_SIZE,
    GL_FRAMEBUFFER_ATTACHMENT_BLUE_SIZE, GL_FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE };
  glGetFramebufferAttachmentParameteriv(
    GL_DRAW_FRAMEBUFFER, attachment, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type);
  glGetFramebufferAttachmentParameteriv(
    GL_DRAW_FRAMEBUFFER, attachment, GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING, &encoding);
  for (int k = 0; k < 4; ++k)
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, attachment, sizes[k], &bits[k]);
  if (glGetError() != GL_NO_ERROR)
    return false;
  // Alpha may be missing (0 bits); colour must be there.
  return type == GL_UNSIGNED_NORMALIZED && encoding == GL_LINEAR && bits[0] > 0 && bits[0] <= 8 && bits[1] > 0 &&
    bits[1] <= 8 && bits[2] > 0 && bits[2] <= 8 && bits[3] <= 8;
}

ImageDisplay::ImageDisplay() = default;

ImageDisplay::~ImageDisplay() = default;

void ImageDisplay::draw(vtkRenderer* ren, const View& view, const float* rgba, double depth)
{
  // A float texture: the framebuffer's rounding is the only one.
  this->drawPixels(ren, view, rgba, VTK_FLOAT, depth);
}

void ImageDisplay::draw(vtkRenderer* ren, const View& view, const std::uint8_t* rgba8, double depth)
{
  // Each texel is its ray rounded to 8 bits; over black an 8-bit framebuffer then holds
  // it as it is, and over anything else colour and alpha were each rounded once before
  // the blend.
  this->drawPixels(ren, view, rgba8, VTK_UNSIGNED_CHAR, depth);
}

void ImageDisplay::drawFromPixelBuffer(vtkRenderer* ren, const View& view, unsigned int pixelBuffer, double depth)
{
  // The texels are read from the buffer, from its start, on the GPU.
  this->drawPixels(ren, view, nullptr, VTK_UNSIGNED_CHAR, depth, pixelBuffer);
}

void ImageDisplay::drawPixels(
  vtkRenderer* ren, const View& view, const void* pixels, int vtkType, double depth, unsigned int pixelBuffer)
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
  vtkOpenGLState* state = win->GetState();
  vtkTextureObject* t = this->Texture;
  // Bound while the texels are read: they then come from the buffer, `pixels` their
  // offset in it.
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pixelBuffer);
  if (t->GetHandle() && t->GetWidth() == unsigned(w) && t->GetHeight() == unsigned(h) && t->GetComponents() == 4 &&
    t->GetVTKDataType() == vtkType)
  {
    // The texture of the last frame has the size and format: its texels replaced, the
    // storage kept.
    int alignment = 4;
    state->vtkglGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
    state->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    t->Activate(); // on a texture unit of its own, as Create2DFromRaw binds it
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, vtkType == VTK_FLOAT ? GL_FLOAT : GL_UNSIGNED_BYTE, pixels);
    state->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  }
  else
  {
    // The texture keeps the formats it was first made with unless told otherwise, and
    // the image may change between float and 8 bits (another framebuffer).
    t->ResetFormatAndType();
    if (!t->Create2DFromRaw(unsigned(w), unsigned(h), 4, vtkType, const_cast<void*>(pixels)))
    {
      glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
      throw vfray::Error(
        std::string("the image could not be made ") + (vtkType == VTK_FLOAT ? "a float texture" : "an 8-bit texture"));
    }
  }
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);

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
