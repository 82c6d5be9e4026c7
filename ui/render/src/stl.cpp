// Binary STL: read, weld identical positions, crease-aware smooth normals.

#include "stl.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <vector>

namespace marionette::render::detail {

namespace {

std::uint32_t bitsOf(float v)
{
    v = v == 0.0f ? 0.0f : v; // −0 and +0 weld
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    return bits;
}

std::uint64_t hashOf(const Eigen::Vector3f& p)
{
    std::uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 3; ++i)
        h = (h ^ bitsOf(p[i])) * 1099511628211ull;
    return h ^ (h >> 31);
}

// Open-addressing table from bit-identical positions to their index in `positions`.
class Welder {
public:
    explicit Welder(std::size_t expected)
    {
        std::size_t size = 16;
        while (size < 2 * expected)
            size *= 2;
        m_slots.assign(size, empty);
        positions.reserve(expected);
    }
    std::uint32_t weld(const Eigen::Vector3f& p)
    {
        const std::size_t mask = m_slots.size() - 1;
        for (std::size_t slot = hashOf(p) & mask;; slot = (slot + 1) & mask) {
            const std::uint32_t id = m_slots[slot];
            if (id == empty) {
                m_slots[slot] = static_cast<std::uint32_t>(positions.size());
                positions.push_back(p);
                return m_slots[slot];
            }
            const Eigen::Vector3f& q = positions[id];
            if (bitsOf(q.x()) == bitsOf(p.x()) && bitsOf(q.y()) == bitsOf(p.y()) && bitsOf(q.z()) == bitsOf(p.z()))
                return id;
        }
    }
    std::vector<Eigen::Vector3f> positions;

private:
    static constexpr std::uint32_t empty = 0xffffffffu;
    std::vector<std::uint32_t> m_slots;
};

} // namespace

std::shared_ptr<CpuMesh> readBinaryStl(const std::string& path, std::string& error, float creaseDegrees)
{
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in)
        return nullptr;
    const auto size = static_cast<std::uint64_t>(in.tellg());
    if (size < 84)
        return nullptr;
    in.seekg(80);
    std::uint32_t count = 0;
    in.read(reinterpret_cast<char*>(&count), 4);
    if (size != 84 + 50ull * count || count == 0)
        return nullptr; // not binary STL (ASCII, or something else): assimp decides
    std::vector<char> data(std::size_t(50) * count);
    if (!in.read(data.data(), std::streamsize(data.size()))) {
        error = path + ": truncated binary STL";
        return nullptr;
    }

    // weld corners with bit-identical positions
    Welder welder(count); // about half as many positions as triangles in a closed mesh
    std::vector<std::uint32_t> corners(3 * std::size_t(count)); // corner → welded position
    std::vector<std::uint32_t> keptFaces;
    keptFaces.reserve(count);
    std::vector<Eigen::Vector3f> faceNormals; // area-weighted (unnormalised)
    faceNormals.reserve(count);
    for (std::uint32_t f = 0; f < count; ++f) {
        const char* record = data.data() + 50 * std::size_t(f) + 12; // skip the file's normal
        std::uint32_t ids[3];
        Eigen::Vector3f p[3];
        for (int k = 0; k < 3; ++k) {
            float xyz[3];
            std::memcpy(xyz, record + 12 * k, 12);
            p[k] = Eigen::Vector3f(xyz[0], xyz[1], xyz[2]);
            if (!p[k].allFinite()) {
                error = path + ": binary STL with a non-finite vertex";
                return nullptr;
            }
            ids[k] = welder.weld(p[k]);
        }
        // degenerate triangles (two corners welded, or no area) are dropped
        const Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]);
        if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2] || !(n.squaredNorm() > 0.0f))
            continue;
        const auto kept = static_cast<std::uint32_t>(keptFaces.size());
        for (int k = 0; k < 3; ++k)
            corners[3 * std::size_t(kept) + std::size_t(k)] = ids[k];
        keptFaces.push_back(f);
        faceNormals.push_back(n);
    }
    const auto faces = static_cast<std::uint32_t>(keptFaces.size());
    if (faces == 0) {
        error = path + ": the mesh has no triangles";
        return nullptr;
    }
    corners.resize(3 * std::size_t(faces));
    data = {};
    const std::vector<Eigen::Vector3f>& positions = welder.positions;

    // faces around each welded position (compressed rows)
    std::vector<std::uint32_t> start(positions.size() + 1, 0);
    for (std::uint32_t c : corners)
        ++start[c + 1];
    for (std::size_t i = 1; i < start.size(); ++i)
        start[i] += start[i - 1];
    std::vector<std::uint32_t> around(corners.size()); // corners, grouped by position
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t c = 0; c < corners.size(); ++c)
            around[fill[corners[c]]++] = static_cast<std::uint32_t>(c);
    }
    std::vector<Eigen::Vector3f> unitNormals(faces);
    for (std::uint32_t f = 0; f < faces; ++f)
        unitNormals[f] = faceNormals[f].normalized();

    // per position: each corner's normal averages the faces around it within the crease angle of
    // its own face; corners with the same normal share a vertex
    const float cosCrease = std::cos(creaseDegrees * std::numbers::pi_v<float> / 180.0f);
    auto mesh = std::make_shared<CpuMesh>();
    mesh->sourcePath = path;
    mesh->indices.resize(corners.size());
    mesh->positions.reserve(positions.size() * 5 / 4);
    mesh->normals.reserve(positions.size() * 5 / 4);
    for (std::size_t position = 0; position < positions.size(); ++position) {
        const std::uint32_t first = static_cast<std::uint32_t>(mesh->positions.size());
        for (std::uint32_t i = start[position]; i < start[position + 1]; ++i) {
            const std::uint32_t corner = around[i];
            const Eigen::Vector3f& own = unitNormals[corner / 3];
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            for (std::uint32_t j = start[position]; j < start[position + 1]; ++j) {
                const std::uint32_t g = around[j] / 3;
                if (unitNormals[g].dot(own) >= cosCrease)
                    sum += faceNormals[g];
            }
            const Eigen::Vector3f normal = sum.squaredNorm() > 0 ? Eigen::Vector3f(sum.normalized()) : own;
            std::uint32_t vertex = first;
            while (vertex < mesh->positions.size() && mesh->normals[vertex].dot(normal) < 0.99999f)
                ++vertex;
            if (vertex == mesh->positions.size()) {
                mesh->positions.push_back(positions[position]);
                mesh->normals.push_back(normal);
            }
            mesh->indices[corner] = vertex;
        }
    }
    return mesh;
}

} // namespace marionette::render::detail
