// Headless rendering: an OSMesa (llvmpipe) OpenGL 3.3 core context hosting a Renderer.
// Only OSMesa* entry points are called here; GL itself goes through the Renderer's loader.

#include "marionette/render/offscreen.hpp"

#include <GL/osmesa.h>

#include <vector>

namespace marionette::render {

namespace {

GlProcAddress osmesaProcAddress(void*, const char* name)
{
    return reinterpret_cast<GlProcAddress>(OSMesaGetProcAddress(name));
}

} // namespace

struct OffscreenRenderer::Impl {
    OSMesaContext context = nullptr;
    // the default framebuffer is never drawn into (the renderer has its own), so it stays tiny
    std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 4 * 4);
    std::unique_ptr<Renderer> renderer;
    std::string error;

    bool makeCurrent()
    {
        return context && OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, 4, 4);
    }
};

OffscreenRenderer::OffscreenRenderer() : m(std::make_unique<Impl>())
{
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                              OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                              OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    m->context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!m->context) {
        m->error = "OSMesa cannot create an OpenGL 3.3 core context";
        return;
    }
    if (!m->makeCurrent()) {
        m->error = "OSMesa cannot make its context current";
        return;
    }
    m->renderer = std::make_unique<Renderer>(osmesaProcAddress, nullptr);
    if (!m->renderer->ok())
        m->error = m->renderer->error();
}

OffscreenRenderer::~OffscreenRenderer()
{
    // GL objects are freed with the context current
    if (m->renderer && m->makeCurrent())
        m->renderer.reset();
    if (m->context)
        OSMesaDestroyContext(m->context);
}

bool OffscreenRenderer::ok() const { return m->renderer && m->renderer->ok(); }
const std::string& OffscreenRenderer::error() const { return m->error; }
Renderer& OffscreenRenderer::renderer() { return *m->renderer; }

QImage OffscreenRenderer::render(const Scene& scene, int width, int height, FrameStats* stats)
{
    if (!ok() || !m->makeCurrent())
        return {};
    return m->renderer->renderImage(scene, width, height, stats);
}

} // namespace marionette::render
