#pragma once
// Headless rendering through OSMesa (llvmpipe): no display, no Qt platform plugin.

#include "marionette/render/renderer.hpp"
#include "marionette/render/scene.hpp"

#include <QImage>
#include <memory>
#include <string>

namespace marionette::render {

// An OSMesa OpenGL 3.3 core context with a Renderer in it. One per thread: it is made current
// on the constructing thread and each call makes it current again on the calling thread.
class OffscreenRenderer {
public:
    OffscreenRenderer();
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    bool ok() const;
    const std::string& error() const;
    Renderer& renderer();

    // The scene as a width × height RGBA image, top row first.
    QImage render(const Scene& scene, int width, int height, FrameStats* stats = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

} // namespace marionette::render
