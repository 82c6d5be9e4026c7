#pragma once
// Loading mesh files through assimp into CPU meshes, each file once, off the caller's thread.
//
// Formats: STL (binary through a fast reader of our own, ASCII through assimp), COLLADA (.dae),
// Wavefront OBJ and whatever else assimp reads; the extension's case does not matter.
// Units and axes: positions are in the file's units (the URDF scale converts, e.g. 0.001 for
// millimetres; nothing is guessed). A DAE's <unit> and node transforms are applied, and its
// declared up axis becomes +z, as ROS tools read COLLADA (a Y_UP file is turned +90° about x).

#include "marionette/render/mesh.hpp"

#include <atomic>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace marionette::render {

// The outcome of loading one file: a mesh, or an error naming the file and the reason.
struct MeshLoadResult {
    std::shared_ptr<const CpuMesh> mesh; // null when loading failed
    std::string error;                   // "FILE: reason", empty on success
};

// Reads one mesh file now, on the calling thread.
MeshLoadResult loadMeshFile(const std::string& path);

// A thread-safe cache keyed by the file path: a file asked for by several links, or by several
// threads at once, is read once and shared.
class MeshCache {
public:
    // Blocks until the file is loaded (or a load already running for it finishes).
    MeshLoadResult get(const std::string& path);
    // The result when the file has already been loaded, without loading; mesh null otherwise.
    MeshLoadResult peek(const std::string& path) const;
    std::size_t size() const;
    void clear();

private:
    mutable std::mutex m_mutex;
    std::map<std::string, std::shared_future<MeshLoadResult>> m_entries;
};

// Loads a list of files into a cache on worker threads, reporting progress; the caller (the UI
// thread) polls progress() or waits. Destroying the job cancels the files not started yet and
// waits for the ones being read.
class MeshLoadJob {
public:
    // `paths` may repeat; each distinct file is loaded once. `threads` ≤ 0: one per core.
    MeshLoadJob(std::shared_ptr<MeshCache> cache, std::vector<std::string> paths, int threads = 0);
    ~MeshLoadJob();
    MeshLoadJob(const MeshLoadJob&) = delete;
    MeshLoadJob& operator=(const MeshLoadJob&) = delete;

    int total() const { return static_cast<int>(m_paths.size()); } // distinct files
    int finished() const { return m_finished.load(); }
    double progress() const { return total() == 0 ? 1.0 : double(finished()) / total(); } // [0, 1]
    bool done() const { return finished() == total(); }
    void wait();
    void cancel(); // workers skip the files not started yet (they count as finished)

private:
    void work();

    std::shared_ptr<MeshCache> m_cache;
    std::vector<std::string> m_paths;
    std::atomic<int> m_next{0};
    std::atomic<int> m_finished{0};
    std::atomic<bool> m_cancelled{false};
    std::vector<std::thread> m_workers;
};

} // namespace marionette::render
