// Qt's side of the renderer: the viewport's surface format, the loader, and a probe for GL.

#include "marionette/render/qtcontext.hpp"

#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>

namespace marionette::render {

namespace {

GlProcAddress qtProcAddress(void* context, const char* name)
{
    return reinterpret_cast<GlProcAddress>(static_cast<QOpenGLContext*>(context)->getProcAddress(name));
}

} // namespace

QSurfaceFormat viewportSurfaceFormat(int samples)
{
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    format.setSamples(samples);
    return format;
}

GlLoader qtGlLoader() { return qtProcAddress; }

bool qtCanCreateGlContext()
{
    // the offscreen platform has no OpenGL; asking it only risks a crash later
    const QString platform = QGuiApplication::platformName();
    if (platform == QLatin1String("offscreen") || platform == QLatin1String("minimal"))
        return false;
    QOpenGLContext context;
    context.setFormat(viewportSurfaceFormat(0));
    if (!context.create())
        return false;
    const QSurfaceFormat format = context.format();
    if (format.majorVersion() < 3 || (format.majorVersion() == 3 && format.minorVersion() < 3))
        return false;
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    const bool current = surface.isValid() && context.makeCurrent(&surface);
    if (current)
        context.doneCurrent();
    return current;
}

} // namespace marionette::render
