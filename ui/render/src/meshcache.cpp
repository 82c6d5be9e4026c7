// Mesh files through assimp into CPU meshes; the cache and the background loading job.

#include "marionette/render/meshcache.hpp"

#include "stl.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

namespace marionette::render {

namespace {

std::string lowerExtension(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// The material's diffuse colour and texture (resolved next to the mesh file).
void readMaterial(const aiMaterial& material, const std::string& meshDir, SubMesh& sub)
{
    aiColor4D diffuse;
    if (material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
        sub.hasColor = true;
        sub.color = Eigen::Vector4f(diffuse.r, diffuse.g, diffuse.b, diffuse.a);
        float opacity = 1.0f;
        if (material.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && opacity > 0.0f)
            sub.color.w() = std::min(sub.color.w(), opacity);
        // an all-transparent diffuse is an exporter's habit, not a wish for invisible parts
        if (sub.color.w() <= 0.01f)
            sub.color.w() = 1.0f;
    }
    aiString texture;
    if (material.GetTextureCount(aiTextureType_DIFFUSE) > 0
        && material.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS && texture.length > 0) {
        std::string name = texture.C_Str();
        if (name.rfind("file://", 0) == 0)
            name = name.substr(7);
        std::filesystem::path file(name);
        if (file.is_relative())
            file = std::filesystem::path(meshDir) / file;
        std::error_code ec;
        if (std::filesystem::exists(file, ec))
            sub.texturePath = file.lexically_normal().string();
    }
}

} // namespace

MeshLoadResult loadMeshFile(const std::string& path)
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return {nullptr, path + ": no such file"};

    // STL face normals are often wrong or zero: rebuild them from the winding, keeping creases
    const bool stl = lowerExtension(path) == ".stl";
    if (stl) {
        std::string error;
        if (auto mesh = detail::readBinaryStl(path, error)) {
            finalizeMesh(*mesh);
            return {std::move(mesh), {}};
        }
        if (!error.empty())
            return {nullptr, error};
    }
    Assimp::Importer importer;
    // assimp turns a DAE's declared up axis into its own y up; ROS wants the declared axis as z
    const bool collada = lowerExtension(path) == ".dae";
    importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 60.0f);
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals
                     | aiProcess_PreTransformVertices | aiProcess_SortByPType | aiProcess_FindDegenerates;
    if (stl)
        flags |= aiProcess_DropNormals;
    const aiScene* scene = importer.ReadFile(path, flags);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
        return {nullptr, path + ": cannot read mesh: " + importer.GetErrorString()};

    auto mesh = std::make_shared<CpuMesh>();
    mesh->sourcePath = path;
    const std::string meshDir = std::filesystem::path(path).parent_path().string();
    std::size_t vertices = 0, indices = 0;
    bool anyUv = false;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
            continue;
        vertices += in->mNumVertices;
        indices += 3 * std::size_t(in->mNumFaces);
        anyUv = anyUv || in->HasTextureCoords(0);
    }
    mesh->positions.reserve(vertices);
    mesh->normals.reserve(vertices);
    if (anyUv)
        mesh->texCoords.reserve(vertices);
    mesh->indices.reserve(indices);

    // one submesh per assimp mesh (PreTransformVertices groups them by material)
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
            continue;
        const auto base = static_cast<std::uint32_t>(mesh->positions.size());
        for (unsigned v = 0; v < in->mNumVertices; ++v) {
            const aiVector3D& p = in->mVertices[v];
            Eigen::Vector3f n = in->HasNormals() ? Eigen::Vector3f(in->mNormals[v].x, in->mNormals[v].y, in->mNormals[v].z)
                                                 : Eigen::Vector3f::Zero();
            if (collada) {
                // y up → z up: a rotation of +90° about x
                mesh->positions.emplace_back(p.x, -p.z, p.y);
                n = Eigen::Vector3f(n.x(), -n.z(), n.y());
            } else {
                mesh->positions.emplace_back(p.x, p.y, p.z);
            }
            const float length = n.norm();
            mesh->normals.push_back(length > 0 && std::isfinite(length) ? Eigen::Vector3f(n / length) : Eigen::Vector3f::UnitZ());
            if (anyUv) {
                if (in->HasTextureCoords(0))
                    mesh->texCoords.emplace_back(in->mTextureCoords[0][v].x, in->mTextureCoords[0][v].y);
                else
                    mesh->texCoords.emplace_back(0.0f, 0.0f);
            }
        }
        SubMesh sub;
        sub.firstIndex = static_cast<std::uint32_t>(mesh->indices.size());
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3)
                continue;
            for (unsigned k = 0; k < 3; ++k)
                mesh->indices.push_back(base + face.mIndices[k]);
        }
        sub.indexCount = static_cast<std::uint32_t>(mesh->indices.size()) - sub.firstIndex;
        // STL carries no material, only assimp's default one
        if (!stl && in->mMaterialIndex < scene->mNumMaterials
            && scene->mMaterials[in->mMaterialIndex]->GetName() != aiString(AI_DEFAULT_MATERIAL_NAME))
            readMaterial(*scene->mMaterials[in->mMaterialIndex], meshDir, sub);
        if (sub.indexCount > 0)
            mesh->subMeshes.push_back(std::move(sub));
    }
    if (mesh->indices.empty())
        return {nullptr, path + ": the mesh has no triangles"};
    finalizeMesh(*mesh);
    return {std::move(mesh), {}};
}

MeshLoadResult MeshCache::get(const std::string& path)
{
    std::promise<MeshLoadResult> promise;
    std::shared_future<MeshLoadResult> future;
    bool mine = false;
    {
        std::lock_guard lock(m_mutex);
        const auto found = m_entries.find(path);
        if (found != m_entries.end()) {
            future = found->second;
        } else {
            future = promise.get_future().share();
            m_entries.emplace(path, future);
            mine = true;
        }
    }
    // the first asker loads, outside the lock; every other one waits for it
    if (mine) {
        try {
            promise.set_value(loadMeshFile(path));
        } catch (...) {
            promise.set_exception(std::current_exception()); // out of memory: every asker hears it
        }
    }
    return future.get();
}

MeshLoadResult MeshCache::peek(const std::string& path) const
{
    std::lock_guard lock(m_mutex);
    const auto found = m_entries.find(path);
    if (found == m_entries.end() || found->second.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return {};
    return found->second.get();
}

std::size_t MeshCache::size() const
{
    std::lock_guard lock(m_mutex);
    return m_entries.size();
}

void MeshCache::clear()
{
    std::lock_guard lock(m_mutex);
    m_entries.clear();
}

MeshLoadJob::MeshLoadJob(std::shared_ptr<MeshCache> cache, std::vector<std::string> paths, int threads)
    : m_cache(std::move(cache))
{
    std::set<std::string> seen;
    for (std::string& path : paths) {
        if (!path.empty() && seen.insert(path).second)
            m_paths.push_back(std::move(path));
    }
    int count = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    count = std::min(count, std::max(1, total()));
    for (int i = 0; i < count && total() > 0; ++i)
        m_workers.emplace_back([this] { work(); });
}

MeshLoadJob::~MeshLoadJob()
{
    cancel();
    wait();
}

void MeshLoadJob::wait()
{
    for (std::thread& worker : m_workers) {
        if (worker.joinable())
            worker.join();
    }
}

void MeshLoadJob::cancel() { m_cancelled = true; }

void MeshLoadJob::work()
{
    for (;;) {
        const int index = m_next.fetch_add(1);
        if (index >= total())
            return;
        if (!m_cancelled)
            m_cache->get(m_paths[std::size_t(index)]);
        m_finished.fetch_add(1);
    }
}

} // namespace marionette::render
