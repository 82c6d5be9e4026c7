#pragma once
// The OpenGL 3.3 core renderer. It draws a Scene into the framebuffer of whatever context is
// current on the calling thread (a QOpenGLContext, an OSMesa context), loading every GL entry
// point through that context's getProcAddress: it never calls a gl* symbol directly.
//
// Threading: a Renderer belongs to one context; create, use and destroy it with that context
// current. Two renderers on two threads with two contexts are independent.

#include "marionette/render/scene.hpp"

#include <QImage>
#include <memory>
#include <string>

namespace marionette::render {

// Returns the address of a GL function of the current context, null when absent.
using GlProcAddress = void (*)();
using GlLoader = GlProcAddress (*)(void* userData, const char* name);

struct FrameStats {
    int drawCalls = 0;
    std::size_t triangles = 0;
};

class Renderer {
public:
    // Loads GL through `loader` (with the context current); check ok() afterwards.
    Renderer(GlLoader loader, void* userData);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    bool ok() const;
    const std::string& error() const; // why the renderer could not start
    std::string glVersion() const;    // e.g. "4.5 (Core Profile) Mesa 22.3.6"

    // Draws the scene into framebuffer object `framebuffer` (0: the default one) of size
    // width × height pixels. With scene.options.samples > 1 and a multisampling context it draws
    // into its own multisampled buffer and resolves into `framebuffer`; with
    // scene.options.resolutionScale < 1 it draws into its own smaller buffer and stretches it.
    FrameStats render(const Scene& scene, unsigned framebuffer, int width, int height);

    // render() into the renderer's own buffer and read it back: top row first, RGBA8888.
    QImage renderImage(const Scene& scene, int width, int height, FrameStats* stats = nullptr);

    // Frees the GPU copies of meshes no scene holds any more (call now and then).
    void collectGarbage();

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

} // namespace marionette::render
