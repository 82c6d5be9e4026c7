// Unit primitives as CPU meshes, and the step that makes any mesh ready (bounds, hierarchy).

#include "marionette/render/mesh.hpp"
#include "marionette/render/picking.hpp"

#include <cmath>
#include <numbers>

namespace marionette::render {

void finalizeMesh(CpuMesh& mesh)
{
    // loaders reserve generously; a cached mesh keeps only what it holds
    mesh.positions.shrink_to_fit();
    mesh.normals.shrink_to_fit();
    mesh.texCoords.shrink_to_fit();
    mesh.indices.shrink_to_fit();
    // bounds
    if (mesh.positions.empty()) {
        mesh.boundsMin = mesh.boundsMax = Eigen::Vector3f::Zero();
    } else {
        mesh.boundsMin = mesh.boundsMax = mesh.positions.front();
        for (const Eigen::Vector3f& p : mesh.positions) {
            mesh.boundsMin = mesh.boundsMin.cwiseMin(p);
            mesh.boundsMax = mesh.boundsMax.cwiseMax(p);
        }
    }
    // one material for the whole mesh when the producer gave none
    if (mesh.subMeshes.empty() && !mesh.indices.empty())
        mesh.subMeshes.push_back(SubMesh{0, static_cast<std::uint32_t>(mesh.indices.size()), false, {0.7f, 0.7f, 0.7f, 1.0f}, {}});
    mesh.bvh = std::make_shared<const Bvh>(mesh);
}

namespace {

void addQuad(CpuMesh& mesh, const Eigen::Vector3f& center, const Eigen::Vector3f& u, const Eigen::Vector3f& v)
{
    // corners center ± u ± v, facing u × v
    const Eigen::Vector3f n = u.cross(v).normalized();
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const Eigen::Vector3f corners[4] = {center - u - v, center + u - v, center + u + v, center - u + v};
    const Eigen::Vector2f uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 4; ++i) {
        mesh.positions.push_back(corners[i]);
        mesh.normals.push_back(n);
        mesh.texCoords.push_back(uv[i]);
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
        mesh.indices.push_back(base + i);
}

std::shared_ptr<const CpuMesh> finish(CpuMesh&& mesh)
{
    auto shared = std::make_shared<CpuMesh>(std::move(mesh));
    finalizeMesh(*shared);
    return shared;
}

} // namespace

std::shared_ptr<const CpuMesh> makeBoxMesh(const Eigen::Vector3f& size)
{
    CpuMesh mesh;
    const Eigen::Vector3f h = size / 2;
    const Eigen::Vector3f x(h.x(), 0, 0), y(0, h.y(), 0), z(0, 0, h.z());
    addQuad(mesh, x, y, z);
    addQuad(mesh, -x, z, y);
    addQuad(mesh, y, z, x);
    addQuad(mesh, -y, x, z);
    addQuad(mesh, z, x, y);
    addQuad(mesh, -z, y, x);
    return finish(std::move(mesh));
}

std::shared_ptr<const CpuMesh> makeCylinderMesh(float radius, float length, int segments)
{
    CpuMesh mesh;
    const float h = length / 2;
    const float step = 2 * std::numbers::pi_v<float> / segments;
    // side: a ring of vertex pairs with radial normals
    for (int i = 0; i <= segments; ++i) {
        const float a = i * step;
        const Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
        for (float z : {-h, h}) {
            mesh.positions.emplace_back(radius * n.x(), radius * n.y(), z);
            mesh.normals.push_back(n);
            mesh.texCoords.emplace_back(float(i) / segments, z > 0 ? 1.0f : 0.0f);
        }
    }
    for (int i = 0; i < segments; ++i) {
        const auto b = static_cast<std::uint32_t>(2 * i);
        for (std::uint32_t k : {b, b + 2, b + 3, b, b + 3, b + 1})
            mesh.indices.push_back(k);
    }
    // caps: fans around a centre vertex
    for (float side : {-1.0f, 1.0f}) {
        const auto center = static_cast<std::uint32_t>(mesh.positions.size());
        const Eigen::Vector3f n(0, 0, side);
        mesh.positions.emplace_back(0, 0, side * h);
        mesh.normals.push_back(n);
        mesh.texCoords.emplace_back(0.5f, 0.5f);
        for (int i = 0; i <= segments; ++i) {
            const float a = i * step;
            mesh.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), side * h);
            mesh.normals.push_back(n);
            mesh.texCoords.emplace_back(0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::sin(a));
        }
        for (int i = 0; i < segments; ++i) {
            const auto a = center + 1 + static_cast<std::uint32_t>(i);
            if (side > 0) {
                mesh.indices.insert(mesh.indices.end(), {center, a, a + 1});
            } else {
                mesh.indices.insert(mesh.indices.end(), {center, a + 1, a});
            }
        }
    }
    return finish(std::move(mesh));
}

std::shared_ptr<const CpuMesh> makeSphereMesh(float radius, int segments, int rings)
{
    CpuMesh mesh;
    for (int r = 0; r <= rings; ++r) {
        const float polar = std::numbers::pi_v<float> * r / rings; // from +z
        for (int s = 0; s <= segments; ++s) {
            const float a = 2 * std::numbers::pi_v<float> * s / segments;
            const Eigen::Vector3f n(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), std::cos(polar));
            mesh.positions.push_back(radius * n);
            mesh.normals.push_back(n);
            mesh.texCoords.emplace_back(float(s) / segments, 1.0f - float(r) / rings);
        }
    }
    const auto row = static_cast<std::uint32_t>(segments + 1);
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const auto a = static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(s);
            const auto b = a + row;
            if (r != 0)
                mesh.indices.insert(mesh.indices.end(), {a, b, a + 1});
            if (r != rings - 1)
                mesh.indices.insert(mesh.indices.end(), {a + 1, b, b + 1});
        }
    }
    return finish(std::move(mesh));
}

std::shared_ptr<const CpuMesh> makeConeMesh(float radius, float length, int segments)
{
    CpuMesh mesh;
    const float step = 2 * std::numbers::pi_v<float> / segments;
    const float slope = radius / length;
    for (int i = 0; i < segments; ++i) {
        // one apex vertex per segment so the side normals stay smooth around
        const float a0 = i * step, a1 = (i + 1) * step, am = (i + 0.5f) * step;
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        for (float a : {a0, a1}) {
            mesh.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
            mesh.normals.push_back(Eigen::Vector3f(std::cos(a), std::sin(a), slope).normalized());
        }
        mesh.positions.emplace_back(0, 0, length);
        mesh.normals.push_back(Eigen::Vector3f(std::cos(am), std::sin(am), slope).normalized());
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
    }
    // base disc facing −z
    const auto center = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.emplace_back(0, 0, 0);
    mesh.normals.emplace_back(0, 0, -1);
    for (int i = 0; i <= segments; ++i) {
        const float a = i * step;
        mesh.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
        mesh.normals.emplace_back(0, 0, -1);
    }
    for (int i = 0; i < segments; ++i) {
        const auto a = center + 1 + static_cast<std::uint32_t>(i);
        mesh.indices.insert(mesh.indices.end(), {center, a + 1, a});
    }
    return finish(std::move(mesh));
}

} // namespace marionette::render
