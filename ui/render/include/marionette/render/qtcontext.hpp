#pragma once
// Running the renderer in a Qt OpenGL context (the interactive viewport), and knowing when Qt
// cannot give one (QT_QPA_PLATFORM=offscreen, no GL driver), so the viewport falls back to
// OffscreenRenderer and shows its images.

#include "marionette/render/renderer.hpp"

class QOpenGLContext;
class QSurfaceFormat;

namespace marionette::render {

// The format the viewport asks for: OpenGL 3.3 core, 24-bit depth, `samples` multisampling.
QSurfaceFormat viewportSurfaceFormat(int samples = 4);

// A loader for Renderer(loader, context): resolves through QOpenGLContext::getProcAddress.
GlLoader qtGlLoader();

// Whether Qt can create an OpenGL 3.3 core context on this platform (creates and drops one).
// Needs a QGuiApplication.
bool qtCanCreateGlContext();

} // namespace marionette::render
