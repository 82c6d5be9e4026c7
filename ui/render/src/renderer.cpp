// The OpenGL 3.3 core renderer: every GL call goes through a glad context table loaded from the
// current context's getProcAddress (never a gl* symbol), so Qt's libOpenGL and OSMesa coexist.
// Over 600 lines on purpose: the shaders, buffers and passes share that one table and the GL
// state each pass leaves for the next; split, every part would have to know the others' state.

#include "marionette/render/renderer.hpp"

#include <glad/gl.h>

#include <QImage>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <unordered_map>

namespace marionette::render {

namespace {

const char* const litVertexShader = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aTexCoord;
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
uniform mat4 uViewProjection;
out vec3 vWorld;
out vec3 vNormal;
out vec2 vTexCoord;
void main() {
    vec4 world = uModel * vec4(aPosition, 1.0);
    vWorld = world.xyz;
    vNormal = uNormalMatrix * aNormal;
    vTexCoord = aTexCoord;
    gl_Position = uViewProjection * world;
}
)";

// Blinn-Phong: a hemispheric ambient (brighter from the sky, world +z) plus a headlight at the eye.
const char* const litFragmentShader = R"(#version 330 core
in vec3 vWorld;
in vec3 vNormal;
in vec2 vTexCoord;
uniform vec4 uColor;
uniform vec3 uEye;
uniform bool uTextured;
uniform sampler2D uTexture;
out vec4 fragColor;
void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing)
        n = -n;
    vec3 toEye = normalize(uEye - vWorld);
    vec4 base = uColor;
    if (uTextured)
        base *= texture(uTexture, vTexCoord);
    float diffuse = max(dot(n, toEye), 0.0);
    // headlight: the half vector between light and eye is the eye direction itself
    float specular = pow(max(dot(n, toEye), 0.0), 64.0) * step(0.0, diffuse);
    float ambient = mix(0.14, 0.34, 0.5 + 0.5 * n.z);
    vec3 color = base.rgb * (ambient + 0.7 * diffuse) + vec3(0.18 * specular);
    fragColor = vec4(color, base.a);
}
)";

const char* const flatVertexShader = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec4 aColor;
uniform mat4 uViewProjection;
out vec4 vColor;
void main() {
    vColor = aColor;
    gl_Position = uViewProjection * vec4(aPosition, 1.0);
}
)";

const char* const flatFragmentShader = R"(#version 330 core
in vec4 vColor;
out vec4 fragColor;
void main() { fragColor = vColor; }
)";

struct GpuMesh {
    std::weak_ptr<const CpuMesh> owner;
    GLuint vao = 0;
    GLuint buffers[4] = {0, 0, 0, 0}; // positions, normals, texture coordinates, indices
};

// A coloured vertex of lines and flat polygons.
struct FlatVertex {
    float position[3];
    float color[4];
};

Eigen::Matrix4f toFloat(const Eigen::Affine3d& transform) { return transform.matrix().cast<float>(); }

// Points the unit z axis along `direction` (unit) at `origin`, scaled (radius, radius, length).
Eigen::Affine3d alongAxis(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double radius, double length)
{
    const Eigen::Quaterniond rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction);
    return Eigen::Translation3d(origin) * rotation * Eigen::Scaling(radius, radius, length);
}

Eigen::Vector4f mixColor(const Eigen::Vector4f& a, const Eigen::Vector4f& b, float t)
{
    Eigen::Vector4f c = (1 - t) * a + t * b;
    c.w() = a.w();
    return c;
}

} // namespace

struct Renderer::Impl {
    GladGLContext gl{};
    bool ok = false;
    std::string error;
    std::string version;

    GLuint litProgram = 0, flatProgram = 0;
    struct {
        GLint model, normalMatrix, viewProjection, color, eye, textured, texture;
    } lit{};
    GLint flatViewProjection = -1;

    std::unordered_map<const CpuMesh*, GpuMesh> meshes;
    std::map<std::string, GLuint> textures; // by path; 0 when the file did not load

    std::shared_ptr<const CpuMesh> unitCylinder, unitCone, unitSphere; // radius 1, length 1

    GLuint flatVao = 0, flatBuffer = 0;
    std::size_t flatCapacity = 0; // vertices
    std::vector<FlatVertex> lineVertices, triangleVertices;

    // own framebuffers: multisampled drawing, single-sampled resolve for reading back
    GLuint msFbo = 0, msColor = 0, msDepth = 0;
    GLuint resolveFbo = 0, resolveColor = 0, resolveDepth = 0;
    int msWidth = 0, msHeight = 0, msSamples = 0;
    int resolveWidth = 0, resolveHeight = 0;
    int maxSamples = 1;
    // the opaque scene's depth, kept while ghosts draw so that none of them hides another
    GLuint depthSaveFbo = 0, depthSave = 0;
    int depthSaveWidth = 0, depthSaveHeight = 0, depthSaveSamples = -1;

    QImage readback; // the last renderImage(), reused

    // per frame
    Eigen::Matrix4f viewProjection = Eigen::Matrix4f::Identity();
    Eigen::Vector3f eye = Eigen::Vector3f::Zero();
    GLuint drawFbo = 0;  // the framebuffer drawScene draws into
    int drawSamples = 0; // its samples, 0 when single-sampled
    FrameStats stats;

    GLuint compile(GLenum type, const char* source);
    GLuint link(const char* vertex, const char* fragment);
    bool init(GlLoader loader, void* userData);
    void destroy();

    GpuMesh& upload(const std::shared_ptr<const CpuMesh>& mesh);
    GLuint texture(const std::string& path);
    void ensureMultisampleBuffer(int width, int height, int samples);
    void ensureResolveBuffer(int width, int height);
    void ensureDepthSaveBuffer(int width, int height, int samples);
    void copyDepth(GLuint from, GLuint to, int width, int height);

    void beginLit();
    void blendOver();
    void drawMesh(const std::shared_ptr<const CpuMesh>& mesh, const Eigen::Affine3d& meshInWorld, bool mirrored,
                  const Eigen::Vector4f& color, const std::string& texturePath = {}, bool useMeshColors = false,
                  const Eigen::Vector4f& tint = Eigen::Vector4f::Ones(), const std::function<Eigen::Vector4f(Eigen::Vector4f)>* adjust = nullptr);
    void drawRobot(const RobotInstance& robot, const RenderOptions& options);
    void drawArrow(const Eigen::Vector3d& from, const Eigen::Vector3d& direction, double length, double radius,
                   const Eigen::Vector4f& color);
    void drawTriad(const Eigen::Isometry3d& frame, double length);
    void addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& color);
    void addTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector4f& color);
    void flushFlat();
    void drawGrid(const RenderOptions& options);
    void drawMarkers(const Scene& scene, float alpha);
    void drawOverlays(const Scene& scene);
    void addPolygon(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector4f& fill, const Eigen::Vector4f& outline);
    void drawGhosts(const Scene& scene, int width, int height);
    void drawOnTop(const Scene& scene);
    void drawScene(const Scene& scene, int width, int height, double aspect);
};

GLuint Renderer::Impl::compile(GLenum type, const char* source)
{
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint status = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &status);
    if (!status) {
        char log[1024] = {};
        gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
        error = std::string("shader does not compile: ") + log;
        gl.DeleteShader(shader);
        return 0;
    }
    return shader;
}

GLuint Renderer::Impl::link(const char* vertex, const char* fragment)
{
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
    if (!vs || !fs)
        return 0;
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint status = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &status);
    if (!status) {
        char log[1024] = {};
        gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
        error = std::string("shader program does not link: ") + log;
        gl.DeleteProgram(program);
        return 0;
    }
    return program;
}

bool Renderer::Impl::init(GlLoader loader, void* userData)
{
    const int loaded = gladLoadGLContextUserPtr(&gl, reinterpret_cast<GLADuserptrloadfunc>(loader), userData);
    if (!loaded) {
        error = "cannot load OpenGL functions (is a context current?)";
        return false;
    }
    if (GLAD_VERSION_MAJOR(loaded) < 3 || (GLAD_VERSION_MAJOR(loaded) == 3 && GLAD_VERSION_MINOR(loaded) < 3)) {
        error = "OpenGL 3.3 is needed, the context offers " + std::to_string(GLAD_VERSION_MAJOR(loaded)) + "."
                + std::to_string(GLAD_VERSION_MINOR(loaded));
        return false;
    }
    if (const auto* text = reinterpret_cast<const char*>(gl.GetString(GL_VERSION)))
        version = text;
    litProgram = link(litVertexShader, litFragmentShader);
    flatProgram = link(flatVertexShader, flatFragmentShader);
    if (!litProgram || !flatProgram)
        return false;
    lit.model = gl.GetUniformLocation(litProgram, "uModel");
    lit.normalMatrix = gl.GetUniformLocation(litProgram, "uNormalMatrix");
    lit.viewProjection = gl.GetUniformLocation(litProgram, "uViewProjection");
    lit.color = gl.GetUniformLocation(litProgram, "uColor");
    lit.eye = gl.GetUniformLocation(litProgram, "uEye");
    lit.textured = gl.GetUniformLocation(litProgram, "uTextured");
    lit.texture = gl.GetUniformLocation(litProgram, "uTexture");
    flatViewProjection = gl.GetUniformLocation(flatProgram, "uViewProjection");

    gl.GenVertexArrays(1, &flatVao);
    gl.GenBuffers(1, &flatBuffer);
    gl.BindVertexArray(flatVao);
    gl.BindBuffer(GL_ARRAY_BUFFER, flatBuffer);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), nullptr);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(FlatVertex),
                           reinterpret_cast<const void*>(offsetof(FlatVertex, color)));
    gl.BindVertexArray(0);

    gl.GetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    unitCylinder = makeCylinderMesh(1.0f, 1.0f, 16);
    unitCone = makeConeMesh(1.0f, 1.0f, 16);
    unitSphere = makeSphereMesh(1.0f, 20, 12);
    return true;
}

void Renderer::Impl::destroy()
{
    if (!gl.DeleteBuffers)
        return;
    for (auto& [key, mesh] : meshes) {
        gl.DeleteVertexArrays(1, &mesh.vao);
        gl.DeleteBuffers(4, mesh.buffers);
    }
    meshes.clear();
    for (auto& [path, id] : textures) {
        if (id)
            gl.DeleteTextures(1, &id);
    }
    textures.clear();
    gl.DeleteVertexArrays(1, &flatVao);
    gl.DeleteBuffers(1, &flatBuffer);
    const GLuint fbos[] = {msFbo, resolveFbo, depthSaveFbo};
    gl.DeleteFramebuffers(3, fbos);
    const GLuint renderbuffers[] = {msColor, msDepth, resolveColor, resolveDepth, depthSave};
    gl.DeleteRenderbuffers(5, renderbuffers);
    if (litProgram)
        gl.DeleteProgram(litProgram);
    if (flatProgram)
        gl.DeleteProgram(flatProgram);
}

GpuMesh& Renderer::Impl::upload(const std::shared_ptr<const CpuMesh>& mesh)
{
    const auto found = meshes.find(mesh.get());
    if (found != meshes.end() && !found->second.owner.expired())
        return found->second;
    if (found != meshes.end()) {
        // a new mesh at the address of a freed one
        gl.DeleteVertexArrays(1, &found->second.vao);
        gl.DeleteBuffers(4, found->second.buffers);
        meshes.erase(found);
    }
    GpuMesh gpu;
    gpu.owner = mesh;
    gl.GenVertexArrays(1, &gpu.vao);
    gl.GenBuffers(4, gpu.buffers);
    gl.BindVertexArray(gpu.vao);
    const auto bytes = [](const auto& v) { return static_cast<GLsizeiptr>(v.size() * sizeof(v[0])); };
    gl.BindBuffer(GL_ARRAY_BUFFER, gpu.buffers[0]);
    gl.BufferData(GL_ARRAY_BUFFER, bytes(mesh->positions), mesh->positions.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
    gl.BindBuffer(GL_ARRAY_BUFFER, gpu.buffers[1]);
    gl.BufferData(GL_ARRAY_BUFFER, bytes(mesh->normals), mesh->normals.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
    if (!mesh->texCoords.empty()) {
        gl.BindBuffer(GL_ARRAY_BUFFER, gpu.buffers[2]);
        gl.BufferData(GL_ARRAY_BUFFER, bytes(mesh->texCoords), mesh->texCoords.data(), GL_STATIC_DRAW);
        gl.EnableVertexAttribArray(2);
        gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector2f), nullptr);
    } else {
        gl.DisableVertexAttribArray(2);
    }
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.buffers[3]);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, bytes(mesh->indices), mesh->indices.data(), GL_STATIC_DRAW);
    gl.BindVertexArray(0);
    return meshes.emplace(mesh.get(), gpu).first->second;
}

GLuint Renderer::Impl::texture(const std::string& path)
{
    const auto found = textures.find(path);
    if (found != textures.end())
        return found->second;
    QImage image(QString::fromStdString(path));
    GLuint id = 0;
    if (!image.isNull()) {
        // GL's first row is the bottom one
        image = image.convertToFormat(QImage::Format_RGBA8888).mirrored();
        gl.GenTextures(1, &id);
        gl.BindTexture(GL_TEXTURE_2D, id);
        gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
        gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width(), image.height(), 0, GL_RGBA, GL_UNSIGNED_BYTE,
                      image.constBits());
        gl.GenerateMipmap(GL_TEXTURE_2D);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    textures.emplace(path, id);
    return id;
}

// samples ≤ 1 makes it single-sampled: a buffer of the renderer's own to draw ghosts in
void Renderer::Impl::ensureMultisampleBuffer(int width, int height, int samples)
{
    samples = samples > 1 ? samples : 0;
    if (msFbo && msWidth == width && msHeight == height && msSamples == samples)
        return;
    if (!msFbo) {
        gl.GenFramebuffers(1, &msFbo);
        gl.GenRenderbuffers(1, &msColor);
        gl.GenRenderbuffers(1, &msDepth);
    }
    gl.BindRenderbuffer(GL_RENDERBUFFER, msColor);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    gl.BindRenderbuffer(GL_RENDERBUFFER, msDepth);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    gl.BindFramebuffer(GL_FRAMEBUFFER, msFbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColor);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msDepth);
    msWidth = width;
    msHeight = height;
    msSamples = samples;
}

void Renderer::Impl::ensureResolveBuffer(int width, int height)
{
    if (resolveFbo && resolveWidth == width && resolveHeight == height)
        return;
    if (!resolveFbo) {
        gl.GenFramebuffers(1, &resolveFbo);
        gl.GenRenderbuffers(1, &resolveColor);
        gl.GenRenderbuffers(1, &resolveDepth);
    }
    gl.BindRenderbuffer(GL_RENDERBUFFER, resolveColor);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.BindRenderbuffer(GL_RENDERBUFFER, resolveDepth);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.BindFramebuffer(GL_FRAMEBUFFER, resolveFbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolveColor);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, resolveDepth);
    resolveWidth = width;
    resolveHeight = height;
}

void Renderer::Impl::ensureDepthSaveBuffer(int width, int height, int samples)
{
    // a depth blit needs the same format and sample count on both sides
    if (depthSaveFbo && depthSaveWidth == width && depthSaveHeight == height && depthSaveSamples == samples)
        return;
    if (!depthSaveFbo) {
        gl.GenFramebuffers(1, &depthSaveFbo);
        gl.GenRenderbuffers(1, &depthSave);
    }
    gl.BindRenderbuffer(GL_RENDERBUFFER, depthSave);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    gl.BindFramebuffer(GL_FRAMEBUFFER, depthSaveFbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthSave);
    gl.DrawBuffer(GL_NONE);
    gl.ReadBuffer(GL_NONE);
    depthSaveWidth = width;
    depthSaveHeight = height;
    depthSaveSamples = samples;
}

void Renderer::Impl::copyDepth(GLuint from, GLuint to, int width, int height)
{
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, from);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    gl.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    gl.BindFramebuffer(GL_FRAMEBUFFER, drawFbo);
}

void Renderer::Impl::blendOver()
{
    // colour over colour; the framebuffer's alpha stays the background's, or a compositor
    // (QOpenGLWidget's) would show the picture through wherever something translucent was drawn
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
}

void Renderer::Impl::beginLit()
{
    gl.UseProgram(litProgram);
    gl.UniformMatrix4fv(lit.viewProjection, 1, GL_FALSE, viewProjection.data());
    gl.Uniform3fv(lit.eye, 1, eye.data());
    gl.Uniform1i(lit.texture, 0);
    gl.Uniform1i(lit.textured, 0);
}

void Renderer::Impl::drawMesh(const std::shared_ptr<const CpuMesh>& mesh, const Eigen::Affine3d& meshInWorld,
                              bool mirrored, const Eigen::Vector4f& color, const std::string& texturePath,
                              bool useMeshColors, const Eigen::Vector4f& tint,
                              const std::function<Eigen::Vector4f(Eigen::Vector4f)>* adjust)
{
    const GpuMesh& gpu = upload(mesh);
    const Eigen::Matrix4f model = toFloat(meshInWorld);
    // normals go through the inverse transpose, so scaled and mirrored normals stay outward
    const Eigen::Matrix3f normalMatrix = meshInWorld.linear().inverse().transpose().cast<float>();
    gl.UniformMatrix4fv(lit.model, 1, GL_FALSE, model.data());
    gl.UniformMatrix3fv(lit.normalMatrix, 1, GL_FALSE, normalMatrix.data());
    // a mirroring transform turns counter-clockwise triangles clockwise
    gl.FrontFace(mirrored ? GL_CW : GL_CCW);
    gl.BindVertexArray(gpu.vao);
    if (mesh->texCoords.empty())
        gl.VertexAttrib2f(2, 0.0f, 0.0f);
    for (const SubMesh& sub : mesh->subMeshes) {
        Eigen::Vector4f c = (useMeshColors && sub.hasColor) ? sub.color : color;
        c = c.cwiseProduct(tint);
        if (adjust)
            c = (*adjust)(c);
        gl.Uniform4fv(lit.color, 1, c.data());
        const std::string& path = !texturePath.empty() ? texturePath : sub.texturePath;
        GLuint id = 0;
        if (!path.empty() && !mesh->texCoords.empty())
            id = texture(path);
        if (id) {
            gl.ActiveTexture(GL_TEXTURE0);
            gl.BindTexture(GL_TEXTURE_2D, id);
        }
        gl.Uniform1i(lit.textured, id ? 1 : 0);
        gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(sub.indexCount), GL_UNSIGNED_INT,
                        reinterpret_cast<const void*>(std::uintptr_t(sub.firstIndex) * sizeof(std::uint32_t)));
        ++stats.drawCalls;
        stats.triangles += sub.indexCount / 3;
    }
    if (mirrored)
        gl.FrontFace(GL_CCW);
}

void Renderer::Impl::drawRobot(const RobotInstance& robot, const RenderOptions& options)
{
    const RobotVisuals& visuals = *robot.visuals;
    const std::size_t count = std::min(visuals.links.size(), robot.linkInWorld.size());
    for (std::size_t l = 0; l < count; ++l) {
        const int link = static_cast<int>(l);
        std::function<Eigen::Vector4f(Eigen::Vector4f)> adjust;
        if (link == robot.highlightLink)
            adjust = [&](Eigen::Vector4f c) { return mixColor(c, options.selectionColor, 0.55f); };
        else if (link == robot.hoverLink)
            adjust = [](Eigen::Vector4f c) { return mixColor(c, Eigen::Vector4f::Ones(), 0.3f); };
        const Eigen::Affine3d linkInWorld(robot.linkInWorld[l].matrix());
        for (const VisualPart& part : visuals.links[l].parts) {
            if (!part.mesh)
                continue;
            drawMesh(part.mesh, linkInWorld * part.meshInLink, part.mirrored, part.color, part.texturePath,
                     part.useMeshColors, robot.tint, adjust ? &adjust : nullptr);
        }
    }
}

void Renderer::Impl::drawArrow(const Eigen::Vector3d& from, const Eigen::Vector3d& direction, double length,
                               double radius, const Eigen::Vector4f& color)
{
    // shaft then head, a quarter of the length
    const Eigen::Vector3d d = direction.normalized();
    const double shaft = 0.78 * length;
    drawMesh(unitCylinder, alongAxis(from + d * shaft / 2, d, radius, shaft), false, color);
    drawMesh(unitCone, alongAxis(from + d * shaft, d, 2.2 * radius, length - shaft), false, color);
}

void Renderer::Impl::drawTriad(const Eigen::Isometry3d& frame, double length)
{
    const Eigen::Vector4f colors[3] = {{0.9f, 0.2f, 0.2f, 1}, {0.2f, 0.8f, 0.2f, 1}, {0.25f, 0.4f, 1.0f, 1}};
    for (int axis = 0; axis < 3; ++axis)
        drawArrow(frame.translation(), frame.linear().col(axis), length, length * 0.04, colors[axis]);
}

void Renderer::Impl::addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& color)
{
    for (const Eigen::Vector3d& p : {a, b})
        lineVertices.push_back({{float(p.x()), float(p.y()), float(p.z())}, {color[0], color[1], color[2], color[3]}});
}

void Renderer::Impl::addTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                 const Eigen::Vector4f& color)
{
    for (const Eigen::Vector3d& p : {a, b, c})
        triangleVertices.push_back({{float(p.x()), float(p.y()), float(p.z())}, {color[0], color[1], color[2], color[3]}});
}

void Renderer::Impl::flushFlat()
{
    // triangles first (fills), then lines over them, in one buffer
    const std::size_t total = triangleVertices.size() + lineVertices.size();
    if (total == 0)
        return;
    gl.UseProgram(flatProgram);
    gl.UniformMatrix4fv(flatViewProjection, 1, GL_FALSE, viewProjection.data());
    gl.BindVertexArray(flatVao);
    gl.BindBuffer(GL_ARRAY_BUFFER, flatBuffer);
    if (total > flatCapacity) {
        flatCapacity = std::max(total, 2 * flatCapacity);
        gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(flatCapacity * sizeof(FlatVertex)), nullptr, GL_STREAM_DRAW);
    }
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(triangleVertices.size() * sizeof(FlatVertex)),
                     triangleVertices.data());
    gl.BufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(triangleVertices.size() * sizeof(FlatVertex)),
                     static_cast<GLsizeiptr>(lineVertices.size() * sizeof(FlatVertex)), lineVertices.data());
    if (!triangleVertices.empty()) {
        gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(triangleVertices.size()));
        ++stats.drawCalls;
    }
    if (!lineVertices.empty()) {
        gl.DrawArrays(GL_LINES, static_cast<GLint>(triangleVertices.size()), static_cast<GLsizei>(lineVertices.size()));
        ++stats.drawCalls;
    }
    gl.BindVertexArray(0);
    triangleVertices.clear();
    lineVertices.clear();
}

void Renderer::Impl::drawGrid(const RenderOptions& options)
{
    if (options.gridSpacing <= 0 || options.gridExtent <= 0)
        return;
    const int half = static_cast<int>(std::floor(options.gridExtent / options.gridSpacing));
    const double extent = half * options.gridSpacing;
    const Eigen::Vector4f minor(0.5f, 0.5f, 0.55f, 0.25f), major(0.6f, 0.6f, 0.65f, 0.6f);
    for (int i = -half; i <= half; ++i) {
        if (i == 0 && options.showWorldAxes)
            continue; // the world axes are drawn there
        const double c = i * options.gridSpacing;
        const Eigen::Vector4f& color = (options.gridMajorEvery > 0 && i % options.gridMajorEvery == 0) ? major : minor;
        addLine({c, -extent, 0}, {c, extent, 0}, color);
        addLine({-extent, c, 0}, {extent, c, 0}, color);
    }
    if (options.showWorldAxes) {
        addLine({-extent, 0, 0}, {extent, 0, 0}, major);
        addLine({0, -extent, 0}, {0, extent, 0}, major);
    }
}

void Renderer::Impl::drawMarkers(const Scene& scene, float alpha)
{
    const Overlays& overlays = scene.overlays;
    const double axis = scene.options.axisLength;
    const auto faded = [alpha](Eigen::Vector4f c) {
        c.w() *= alpha;
        return c;
    };
    // effectors, their targets and the line between them while the target is not reached
    for (const EffectorMarker& effector : overlays.effectors) {
        drawMesh(unitSphere, Eigen::Translation3d(effector.position) * Eigen::Scaling(0.018), false, faded(effector.color));
        if (!effector.hasTarget)
            continue;
        if (alpha >= 1.0f)
            drawTriad(effector.target, axis * 0.4);
        const Eigen::Vector4f targetColor = effector.targetReached ? Eigen::Vector4f(0.3f, 0.9f, 0.4f, 1.0f)
                                                                   : Eigen::Vector4f(1.0f, 0.3f, 0.3f, 1.0f);
        drawMesh(unitSphere, Eigen::Translation3d(effector.target.translation()) * Eigen::Scaling(0.012), false,
                 faded(targetColor));
        if (!effector.targetReached)
            addLine(effector.position, effector.target.translation(), faded(targetColor));
    }
    for (const Point& point : overlays.points)
        drawMesh(unitSphere, Eigen::Translation3d(point.position) * Eigen::Scaling(point.radius), false, faded(point.color));
    for (const Line& line : overlays.lines)
        addLine(line.from, line.to, faded(line.color));
    // centre of mass, its vertical and its ground projection
    if (overlays.centerOfMass.show) {
        const Eigen::Vector3d& c = overlays.centerOfMass.position;
        const Eigen::Vector4f color = overlays.centerOfMass.insideSupport ? Eigen::Vector4f(0.2f, 0.9f, 0.3f, 1.0f)
                                                                          : Eigen::Vector4f(0.95f, 0.25f, 0.2f, 1.0f);
        drawMesh(unitSphere, Eigen::Translation3d(c) * Eigen::Scaling(0.025), false, faded(color));
        const Eigen::Vector3d ground(c.x(), c.y(), 0.0);
        addLine(c, ground, faded(color));
        drawMesh(unitCylinder, Eigen::Translation3d(ground) * Eigen::Scaling(0.03, 0.03, 0.002), false, faded(color));
    }
}

void Renderer::Impl::addPolygon(const std::vector<Eigen::Vector3d>& v, const Eigen::Vector4f& fill,
                                const Eigen::Vector4f& outline)
{
    // a translucent fill and an outline
    for (std::size_t i = 1; i + 1 < v.size(); ++i)
        addTriangle(v[0], v[i], v[i + 1], fill);
    if (outline.w() <= 0.0f)
        return;
    for (std::size_t i = 0; i < v.size() && v.size() > 1; ++i)
        addLine(v[i], v[(i + 1) % v.size()], outline);
}

void Renderer::Impl::drawOverlays(const Scene& scene)
{
    const Overlays& overlays = scene.overlays;
    drawMarkers(scene, 1.0f);
    if (overlays.supportPolygon.size() >= 2) {
        std::vector<Eigen::Vector3d> lifted = overlays.supportPolygon;
        for (Eigen::Vector3d& p : lifted)
            p.z() += 0.001; // above the grid
        addPolygon(lifted, {0.2f, 0.8f, 0.3f, 0.3f}, {0.2f, 0.9f, 0.3f, 1.0f});
    }
    for (const Polygon& p : overlays.polygons)
        addPolygon(p.vertices, p.fill, p.outline);
}

void Renderer::Impl::drawGhosts(const Scene& scene, int width, int height)
{
    std::vector<const RobotInstance*> ghosts;
    for (const RobotInstance& robot : scene.robots) {
        if (robot.visuals && robot.tint.w() < 0.999f)
            ghosts.push_back(&robot);
    }
    if (ghosts.empty())
        return;
    // far to near, so that each blends over the ones behind it
    const Eigen::Vector3d eyeInWorld = scene.camera.eye();
    std::vector<std::pair<double, const RobotInstance*>> byDistance;
    for (const RobotInstance* ghost : ghosts) {
        const Eigen::AlignedBox3d box = robotBounds(*ghost->visuals, ghost->linkInWorld);
        byDistance.emplace_back(box.isEmpty() ? 0.0 : (box.center() - eyeInWorld).norm(), ghost);
    }
    std::stable_sort(byDistance.begin(), byDistance.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

    // each ghost lays down its own depth first so that only its nearest surface blends, then the
    // opaque scene's depth comes back: ghosts neither hide one another nor what is drawn after
    ensureDepthSaveBuffer(width, height, drawSamples);
    copyDepth(drawFbo, depthSaveFbo, width, height);
    gl.Enable(GL_BLEND);
    blendOver();
    for (const auto& [distance, ghost] : byDistance) {
        beginLit();
        gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        gl.DepthMask(GL_TRUE);
        gl.DepthFunc(GL_LESS);
        drawRobot(*ghost, scene.options);
        gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        gl.DepthMask(GL_FALSE);
        gl.DepthFunc(GL_LEQUAL);
        drawRobot(*ghost, scene.options);
        gl.DepthMask(GL_TRUE);
        gl.DepthFunc(GL_LESS);
        copyDepth(depthSaveFbo, drawFbo, width, height);
    }
}

void Renderer::Impl::drawOnTop(const Scene& scene)
{
    const OnTopOverlay& onTop = scene.overlays.onTop;
    if (onTop.polygons.empty() && onTop.lines.empty())
        return;
    gl.Disable(GL_DEPTH_TEST);
    gl.DepthMask(GL_FALSE);
    gl.Enable(GL_BLEND);
    blendOver();
    for (const Polygon& p : onTop.polygons)
        addPolygon(p.vertices, p.fill, p.outline);
    for (const Line& line : onTop.lines)
        addLine(line.from, line.to, line.color);
    flushFlat();
    gl.DepthMask(GL_TRUE);
    gl.Enable(GL_DEPTH_TEST);
}

// aspect: the frame's width / height, which a reduced drawing's rounded size only approximates
void Renderer::Impl::drawScene(const Scene& scene, int width, int height, double aspect)
{
    const RenderOptions& options = scene.options;
    const Camera& camera = scene.camera;
    viewProjection = (camera.projection(aspect) * camera.view()).cast<float>();
    eye = camera.eye().cast<float>();

    gl.Viewport(0, 0, width, height);
    gl.ClearColor(options.background[0], options.background[1], options.background[2], options.background[3]);
    gl.ClearDepth(1.0);
    gl.DepthMask(GL_TRUE);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_BLEND);
    gl.FrontFace(GL_CCW);

    // opaque robots and solid markers
    beginLit();
    for (const RobotInstance& robot : scene.robots) {
        if (robot.visuals && robot.tint.w() >= 0.999f)
            drawRobot(robot, options);
    }
    if (options.showWorldAxes)
        drawTriad(Eigen::Isometry3d::Identity(), options.axisLength);
    for (const RobotInstance& robot : scene.robots) {
        if (!robot.visuals || robot.tint.w() < 0.999f)
            continue;
        const Model& model = *robot.visuals->model;
        if (robot.showLinkFrames) {
            for (std::size_t l = 0; l < robot.linkInWorld.size(); ++l)
                drawTriad(robot.linkInWorld[l], options.axisLength / 3);
        }
        if (robot.showJointAxes) {
            for (const Joint& joint : model.joints) {
                if (!joint.movable() || joint.childLink < 0 || std::size_t(joint.childLink) >= robot.linkInWorld.size())
                    continue;
                // the joint frame is the child link frame; the axis is given in it
                const Eigen::Isometry3d& frame = robot.linkInWorld[std::size_t(joint.childLink)];
                drawArrow(frame.translation(), frame.linear() * joint.axis, options.axisLength * 0.6,
                          options.axisLength * 0.02, {1.0f, 0.85f, 0.2f, 1.0f});
            }
        }
    }
    drawOverlays(scene);

    // translucent: grid, lines and fills, blended over the opaque scene
    gl.Enable(GL_BLEND);
    blendOver();
    if (options.showGrid)
        drawGrid(options);
    gl.DepthMask(GL_FALSE);
    flushFlat();
    gl.DepthMask(GL_TRUE);

    drawGhosts(scene, width, height);

    // markers hidden behind the robot show through, faintly
    gl.DepthMask(GL_FALSE);
    gl.DepthFunc(GL_GREATER);
    beginLit();
    drawMarkers(scene, 0.3f);
    flushFlat();
    gl.DepthFunc(GL_LESS);
    gl.DepthMask(GL_TRUE);

    drawOnTop(scene);
    gl.Disable(GL_BLEND);
    gl.BindVertexArray(0);
    gl.UseProgram(0);
}

Renderer::Renderer(GlLoader loader, void* userData) : m(std::make_unique<Impl>())
{
    m->ok = m->init(loader, userData);
}

Renderer::~Renderer() { m->destroy(); }

bool Renderer::ok() const { return m->ok; }
const std::string& Renderer::error() const { return m->error; }
std::string Renderer::glVersion() const { return m->version; }

FrameStats Renderer::render(const Scene& scene, unsigned framebuffer, int width, int height)
{
    m->stats = {};
    if (!m->ok || width <= 0 || height <= 0)
        return m->stats;
    const double aspect = double(width) / height;
    // a reduced frame: fewer pixels to shade, stretched back up; a multisample resolve cannot
    // stretch, so it is single-sampled
    const double scale = scene.options.resolutionScale;
    const bool reduced = scale > 0.0 && scale < 1.0;
    const int drawWidth = reduced ? std::max(1, int(std::lround(width * scale))) : width;
    const int drawHeight = reduced ? std::max(1, int(std::lround(height * scale))) : height;
    const int samples = reduced ? 1 : std::min(scene.options.samples, m->maxSamples);
    // ghosts save and restore depth by blits, which need a depth format the renderer knows
    const bool ghosts = std::any_of(scene.robots.begin(), scene.robots.end(),
                                    [](const RobotInstance& r) { return r.visuals && r.tint.w() < 0.999f; });
    if (reduced || samples > 1 || (ghosts && framebuffer != m->resolveFbo)) {
        // draw into the renderer's own buffer (multisampled, smaller or plain), then blit into the caller's
        m->ensureMultisampleBuffer(drawWidth, drawHeight, samples);
        m->gl.BindFramebuffer(GL_FRAMEBUFFER, m->msFbo);
        if (samples > 1)
            m->gl.Enable(GL_MULTISAMPLE);
        m->drawFbo = m->msFbo;
        m->drawSamples = m->msSamples;
        m->drawScene(scene, drawWidth, drawHeight, aspect);
        m->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m->msFbo);
        m->gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
        m->gl.BlitFramebuffer(0, 0, drawWidth, drawHeight, 0, 0, width, height, GL_COLOR_BUFFER_BIT, reduced ? GL_LINEAR : GL_NEAREST);
        m->gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    } else {
        m->gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        m->drawFbo = framebuffer;
        m->drawSamples = 0;
        m->drawScene(scene, width, height, aspect);
    }
    return m->stats;
}

QImage Renderer::renderImage(const Scene& scene, int width, int height, FrameStats* stats)
{
    if (!m->ok || width <= 0 || height <= 0)
        return {};
    m->ensureResolveBuffer(width, height);
    const FrameStats frame = render(scene, m->resolveFbo, width, height);
    if (stats)
        *stats = frame;
    // one image reused frame after frame: fresh multi-megabyte buffers cost more in page faults
    // than the copies themselves (a caller still holding the last frame makes bits() detach)
    if (m->readback.size() != QSize(width, height))
        m->readback = QImage(width, height, QImage::Format_RGBA8888);
    uchar* bits = m->readback.bits();
    m->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m->resolveFbo);
    m->gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    m->gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bits);
    m->gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    // GL rows are bottom-up: flip in place
    const auto stride = static_cast<std::size_t>(m->readback.bytesPerLine());
    for (int y = 0; y < height / 2; ++y)
        std::swap_ranges(bits + std::size_t(y) * stride, bits + std::size_t(y + 1) * stride,
                         bits + std::size_t(height - 1 - y) * stride);
    return m->readback;
}

void Renderer::collectGarbage()
{
    for (auto it = m->meshes.begin(); it != m->meshes.end();) {
        if (it->second.owner.expired()) {
            m->gl.DeleteVertexArrays(1, &it->second.vao);
            m->gl.DeleteBuffers(4, it->second.buffers);
            it = m->meshes.erase(it);
        } else {
            ++it;
        }
    }
}

} // namespace marionette::render
